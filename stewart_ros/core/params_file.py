# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Reading a ROS 2 params file the way the nodes' ROS client library reads it, without ROS.

The nodes get their parameters from rcl's YAML parser; ``stewart check-config`` and the
CLI must read a file exactly as they do, or the check would pass files the nodes refuse
(and the reverse). rcl types each scalar by its text, not by YAML 1.1's rules (which
PyYAML follows): quoted scalars and ``!!str`` are strings; otherwise ``true``/``yes``/``on``
(and capitalised forms) are booleans, whatever C's ``strtol`` reads completely is an
integer (``010`` is octal 8, ``0x10`` is 16), whatever ``strtod`` reads completely without
a range error is a float (``1e-3``, ``inf``, ``nan``, ``.inf``, ``0x1p3``; not ``1e400``,
nor ``1e-310``), and everything else is a string (``~``, ``null``, ``1_000``, ``1e400``).
A list holds values of one type (``[0, 0, 1.0]`` is refused), an empty list has no type,
nested mappings under ``ros__parameters`` give dotted names (``qos_overrides./topic...``),
aliases (``*name``) are refused and an empty value is an error.

The file is walked event by event (no recursion, so no nesting depth can exhaust the
stack) and an alias is refused at its first occurrence (no expansion, so an alias "bomb"
costs nothing).
"""

from dataclasses import dataclass, field
import math
import re

from stewart_ros.core.input_files import read_bytes
import yaml

#: Largest params file read, bytes (an endless stream such as /dev/zero is refused, not
#: read until memory runs out).
MAX_FILE_BYTES = 16_000_000

#: Section name of the parameters every node reads.
ALL_NODES = '/**'

#: rcl's booleans (plain scalars only).
_TRUE = frozenset(('Y', 'y', 'yes', 'Yes', 'YES', 'true', 'True', 'TRUE', 'on', 'On', 'ON'))
_FALSE = frozenset(('N', 'n', 'no', 'No', 'NO', 'false', 'False', 'FALSE', 'off', 'Off',
                    'OFF'))
#: The YAML spellings of infinity and NaN that rcl accepts besides C's.
_YAML_SPECIAL = {'.nan': math.nan, '.NaN': math.nan, '.NAN': math.nan}
_YAML_SPECIAL.update({sign + inf: (-math.inf if sign == '-' else math.inf)
                      for sign in ('', '+', '-') for inf in ('.inf', '.Inf', '.INF')})
#: What C's strtol(text, &end, 0) consumes completely.
_C_INTEGER = re.compile(r'\s*([+-]?)(?:0[xX]([0-9a-fA-F]+)|(0[0-7]*)|([1-9][0-9]*))')
#: What C's strtod consumes completely (decimal, hexadecimal, inf, nan).
_C_DECIMAL = re.compile(r'\s*[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?')
_C_HEX = re.compile(r'\s*([+-]?)(0[xX](?:[0-9a-fA-F]+\.?[0-9a-fA-F]*|\.[0-9a-fA-F]+)'
                    r'(?:[pP][+-]?[0-9]+)?)')
_C_SPECIAL = re.compile(r'\s*([+-]?)(inf|infinity|nan(?:\([0-9A-Za-z_]*\))?)', re.I)
_INT64 = 2 ** 63
_SMALLEST_NORMAL = 2.2250738585072014e-308
_STR_TAG = 'tag:yaml.org,2002:str'
_PARAMS_KEY = 'ros__parameters'
#: One node name or namespace token (ROS naming rules), or a wildcard.
_NAME_TOKEN = re.compile(r'[A-Za-z_][A-Za-z0-9_]*|\*\*?')


class ParamsFileError(ValueError):
    """A params file that the ROS client library would refuse; the message says where."""


@dataclass
class ParamsFile:
    """
    The sections of a params file, each a flat dict of parameter names to values.

    :ivar sections: node name (``/**``, ``ik_node``, ``/ns/fk_node``...) -> parameters.
    :ivar lines: ``(section, name)`` -> line of the value (1-based), for messages.
    :ivar duplicates: ``(section, name, first line, later line)`` of keys given twice in
        one section (the later value is the one the nodes get).
    """

    sections: dict = field(default_factory=dict)
    lines: dict = field(default_factory=dict)
    duplicates: list = field(default_factory=list)


def _c_integer(text: str):
    match = _C_INTEGER.fullmatch(text)
    if match is None:
        return None
    sign, hexa, octal, decimal = match.groups()
    digits = hexa or octal or decimal
    if len(digits) > 24:             # far beyond int64 in any base: strtol's range error
        return None
    value = int(hexa, 16) if hexa else int(octal, 8) if octal else int(decimal)
    value = -value if sign == '-' else value
    return value if -_INT64 <= value < _INT64 else None


def _c_double(text: str):
    special = _C_SPECIAL.fullmatch(text)
    if special is not None:
        value = math.nan if special.group(2).lower().startswith('nan') else math.inf
        return -value if special.group(1) == '-' else value
    hexa = _C_HEX.fullmatch(text)
    if hexa is not None:
        mantissa = hexa.group(2)
        if 'p' not in mantissa.lower():
            mantissa += 'p0'
        try:
            value = float.fromhex(mantissa)
        except OverflowError:
            return None
        return -value if hexa.group(1) == '-' else value
    if _C_DECIMAL.fullmatch(text) is None:
        return None
    value = float(text)
    # strtod reports a range error on overflow and on underflow (a subnormal or zero
    # result of a non-zero number); rcl then keeps the text as a string.
    nonzero = re.search(r'[1-9]', re.split(r'[eE]', text)[0]) is not None
    if math.isinf(value) or (nonzero and abs(value) < _SMALLEST_NORMAL):
        return None
    return value


def scalar_value(text: str, style, tag=None):
    """
    Type one scalar of a params file as rcl does: bool, int, float or str.

    :param text: the scalar's text.
    :param style: PyYAML's scalar style (None or empty: plain; quotes or block indicators).
    :param tag: the resolved tag, if any (``!!str`` makes a string).
    """
    if style in ("'", '"') or tag == _STR_TAG:
        return text
    if text in _TRUE:
        return True
    if text in _FALSE:
        return False
    integer = _c_integer(text)
    if integer is not None:
        return integer
    if text in _YAML_SPECIAL:
        return _YAML_SPECIAL[text]
    double = _c_double(text)
    return text if double is None else double


def _type_name(value) -> str:
    if isinstance(value, bool):
        return 'boolean'
    return {int: 'integer', float: 'float', str: 'string'}[type(value)]


def _parser(data: bytes):
    loader = getattr(yaml, 'CSafeLoader', yaml.SafeLoader)
    return yaml.parse(data, Loader=loader)


class _Walker:
    """Builds :class:`ParamsFile` from YAML events (the state machine of rcl's parser)."""

    def __init__(self, path):
        self.path = path
        self.out = ParamsFile()
        # Stack of open mappings: each entry is ['node', names] above ros__parameters or
        # ['params', section, prefix] inside; the pending key of the innermost mapping.
        self.stack = []
        self.key = None
        self.sequence = None            # [name, section, line, values] while in a list

    def error(self, line: int, message: str) -> ParamsFileError:
        return ParamsFileError(f'{self.path}: line {line}: {message}')

    def run(self, events) -> ParamsFile:
        documents = 0
        for event in events:
            line = event.start_mark.line + 1
            if isinstance(event, yaml.AliasEvent):
                raise self.error(line, f'alias *{event.anchor}: aliases are not supported '
                                 '(the ROS params-file parser refuses them)')
            if isinstance(event, yaml.DocumentStartEvent):
                documents += 1
                if documents > 1:
                    raise self.error(line, 'more than one YAML document')
            elif isinstance(event, yaml.MappingStartEvent):
                self.start_mapping(line)
            elif isinstance(event, yaml.MappingEndEvent):
                self.stack.pop()
                self.key = None
            elif isinstance(event, yaml.SequenceStartEvent):
                self.start_sequence(line)
            elif isinstance(event, yaml.SequenceEndEvent):
                self.end_sequence()
            elif isinstance(event, yaml.ScalarEvent):
                self.scalar(event, line)
        if documents == 0 or not self.out.sections:
            raise ParamsFileError(f'{self.path}: no ros__parameters found (expected '
                                  '"/**:" or a node name, then "ros__parameters:")')
        return self.out

    def start_mapping(self, line: int) -> None:
        if self.sequence is not None:
            raise self.error(line, f'{self.sequence[0]}: a list may hold only values, not '
                             'mappings')
        if not self.stack:
            self.stack.append(['node', []])
            return
        if self.key is None:
            raise self.error(line, 'a mapping cannot be a key')
        top = self.stack[-1]
        if top[0] == 'node':
            if self.key.startswith(_PARAMS_KEY):
                if not top[1]:
                    raise self.error(line, f'{_PARAMS_KEY} needs a node name above it '
                                     '(e.g. "/**:")')
                section = self.section_name(top[1], line)
                self.out.sections.setdefault(section, {})
                self.stack.append(['params', section, ''])
            else:
                self.stack.append(['node', top[1] + [self.key]])
        else:
            self.stack.append(['params', top[1], top[2] + self.key + '.'])
        self.key = None

    def section_name(self, names, line: int) -> str:
        name = '/'.join(names)
        if name == ALL_NODES:
            return name
        tokens = name.lstrip('/').split('/')
        for token in tokens:
            if not _NAME_TOKEN.fullmatch(token):
                raise self.error(line, f'"{name}" is not a valid node name or namespace')
        return name

    def start_sequence(self, line: int) -> None:
        if self.sequence is not None:
            raise self.error(line, f'{self.sequence[0]}: a list may hold only values, not '
                             'lists')
        top = self.stack[-1] if self.stack else None
        if top is None or top[0] != 'params':
            raise self.error(line, f'a list before {_PARAMS_KEY}')
        if self.key is None:
            raise self.error(line, 'a list cannot be a key')
        self.sequence = [top[2] + self.key, top[1], line, []]
        self.key = None

    def end_sequence(self) -> None:
        name, section, line, values = self.sequence
        self.sequence = None
        kinds = {_type_name(v) for v in values}
        if len(kinds) > 1:
            hint = ' (write 1.0, not 1)' if kinds == {'integer', 'float'} else ''
            raise self.error(line, f'{name}: a list must hold values of one type, got '
                             f'{" and ".join(sorted(kinds))}{hint}')
        self.store(section, name, values, line)

    def scalar(self, event, line: int) -> None:
        if self.sequence is not None:
            if not event.style and event.value == '':
                raise self.error(line, f'{self.sequence[0]}: empty value in the list')
            self.sequence[3].append(scalar_value(event.value, event.style, event.tag))
            return
        if not self.stack:
            raise self.error(line, 'expected a mapping of node names to ros__parameters')
        top = self.stack[-1]
        if self.key is None:
            if event.value == '':
                raise self.error(line, 'empty key')
            self.key = event.value
            return
        key, self.key = self.key, None
        if top[0] == 'node':
            if key.startswith(_PARAMS_KEY):
                raise self.error(line, f'{key} must be a mapping of parameter names to '
                                 'values')
            raise self.error(line, f'{key}: a value before {_PARAMS_KEY}')
        name = top[2] + key
        if not event.style and event.value == '':     # plain style: None or ''
            raise self.error(line, f'{name}: no value (write the value, or leave the '
                             'parameter out for its default)')
        self.store(top[1], name, scalar_value(event.value, event.style, event.tag), line)

    def store(self, section: str, name: str, value, line: int) -> None:
        params = self.out.sections[section]
        if name in params:
            self.out.duplicates.append((section, name, self.out.lines[section, name], line))
        params[name] = value
        self.out.lines[section, name] = line


def read_params_file(path) -> ParamsFile:
    """
    Read a params file as the ROS client library reads it.

    :raises ParamsFileError: naming the file, the line and the problem (not readable, not
        text, not YAML, aliases, mixed lists, empty values...).
    """
    try:
        data = read_bytes(path, MAX_FILE_BYTES)
    except OSError as err:
        raise ParamsFileError(f'{path}: cannot read: {err.strerror or err}') from err
    if len(data) > MAX_FILE_BYTES:
        raise ParamsFileError(f'{path}: larger than {MAX_FILE_BYTES} bytes: not a params file')
    try:
        return _Walker(path).run(_parser(data))
    except yaml.MarkedYAMLError as err:
        mark = err.problem_mark or err.context_mark
        where = f'line {mark.line + 1}: ' if mark is not None else ''
        reason = ' '.join(str(err.problem or err.context).split())
        raise ParamsFileError(f'{path}: {where}not valid YAML: {reason}') from err
    except (yaml.YAMLError, UnicodeError) as err:
        reason = ' '.join(str(err).split())
        raise ParamsFileError(f'{path}: not a YAML text file (UTF-8, or UTF-16 with a '
                              f'byte-order mark): {reason}') from err
