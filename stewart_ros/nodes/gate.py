# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
The one validation of a parameter set: what every node runs at start-up, and check-config.

:func:`check_parameters` takes the parameters a node gets (its params-file sections,
``-p`` overrides) as a flat dict and returns every problem at once, each a message that
starts with the parameter's name (``stewart check-config``: node checks start with the
node that refuses):

1. the mechanism (``stewart`` or ``3prs``) chooses the schema: the mechanism's parameters
   and those of every node of the suite for that mechanism (:mod:`stewart_ros.nodes.specs`);
2. each given key: a parameter that no node of the suite declares, with the nearest known
   name (unless ``allow_unknown_parameters`` is true); a wrong type, size or range (an
   integer is accepted where a float is meant) of the mechanism's parameters and of the
   node's own (check-config: of every node's); a malformed QoS override;
3. each required parameter that is missing;
4. the mechanism's factory (geometry, limits, the home pose), once its parameters are valid;
5. each node's own start-up checks (``check`` of its ``*_params`` module: the FK tracker's
   settings, the dynamics model and mass properties...), once the mechanism is valid.

Each problem is a :class:`~stewart_ros.core.params.Problem`: its text, and the parameter
it concerns (``stewart check-config`` gives that parameter's line in the file).

It is pure (no ROS): the nodes call it on their parameter overrides before declaring a
parameter and on every runtime change (:mod:`stewart_ros.nodes.snapshot`), the
``stewart`` commands on the file they read.
"""

from dataclasses import dataclass, field

from stewart_ros.core.params import (ALLOW_UNKNOWN_PARAMETER, coerce, ConfigError, Problem,
                                     qos_override_problems, QOS_OVERRIDES, ROS_PARAMETERS,
                                     unknown_parameters)
from stewart_ros.core.registry import (DEFAULT_MECHANISM, mechanism_from_parameters, MECHANISMS,
                                       parameter_specs)
from stewart_ros.nodes.specs import (node_parameter_modules, node_specs, other_mechanism_specs,
                                     SUITE_PARAMETERS, suite_specs)

#: Appended once to a start-up refusal that names unknown parameters.
UNKNOWN_HINT = ('allow_unknown_parameters: true accepts parameters that no node of the suite '
                'declares')


@dataclass(frozen=True)
class Checked:
    """
    Result of :func:`check_parameters`.

    :ivar problems: every problem (:class:`~stewart_ros.core.params.Problem`), in file
        order then by stage; empty when all is well.
    :ivar unknown: those of ``problems`` that name a parameter no node declares.
    :ivar values: every parameter of the mechanism and the nodes, coerced (integers given
        for floats are floats), defaults filled in; only meaningful without problems.
    :ivar mechanism: the mechanism adapter, when its parameters are valid.
    :ivar skipped: the stages not run because an earlier one failed (for a note).
    """

    problems: tuple
    unknown: tuple = ()
    values: dict = field(default_factory=dict)
    mechanism: object = None
    skipped: tuple = ()

    @property
    def ok(self) -> bool:
        """Tell whether the parameters are valid."""
        return not self.problems


def _mechanism_name(params: dict):
    name = params.get('mechanism', DEFAULT_MECHANISM)
    if isinstance(name, str) and name in MECHANISMS:
        return name, None
    return None, Problem(f'mechanism: {name!r} is not a mechanism of the suite (expected one '
                         f'of {", ".join(MECHANISMS)})', 'mechanism')


def check_parameters(params: dict, node: str | None = None) -> Checked:
    """
    Validate a flat parameter dict as the nodes of the suite do at start-up.

    :param params: parameter names to values (bool, int, float, str or lists of them), as
        a params file gives them (:func:`stewart_ros.core.params.load_params_file`) or as a
        node's overrides hold them.
    :param node: the node that starts (``ik_node``...): its own parameters and checks and
        the mechanism's; the parameters of the other nodes are known (not unknown) but
        theirs to check. None: every node's (``stewart check-config``), each node check's
        problem prefixed with the node that refuses.
    :returns: a :class:`Checked` with every problem.
    """
    name, problem = _mechanism_name(params)
    if problem is not None:
        return Checked((problem,), skipped=('every other check',))
    modules = node_parameter_modules()
    if node is not None:
        modules = {node: modules[node]} if node in modules else {}
    checked_specs = SUITE_PARAMETERS + ROS_PARAMETERS + parameter_specs(name) + tuple(
        s for m in modules.values() for s in node_specs(m, name))
    specs = {}
    for spec in checked_specs:
        specs.setdefault(spec.name, spec)
    problems, invalid, values = [], set(), {}
    for key, value in params.items():
        if key in specs:
            coerced, problem = coerce(specs[key], value)
            if problem is None:
                values[key] = coerced
            else:
                problems.append(problem)
                invalid.add(key)
    qos_problems, qos_unknown = qos_override_problems(params)
    problems += qos_problems
    allow = values.get(ALLOW_UNKNOWN_PARAMETER.name, ALLOW_UNKNOWN_PARAMETER.default)
    unknown = [] if allow else unknown_parameters(
        {k: v for k, v in params.items() if not k.startswith(QOS_OVERRIDES)},
        suite_specs(name), other_mechanism_specs(name)) + qos_unknown
    problems = unknown + problems
    for spec in specs.values():
        if spec.name not in params:
            if spec.default is None:
                problems.append(Problem(f'{spec.name}: required parameter is missing',
                                        spec.name))
                invalid.add(spec.name)
            else:
                values[spec.name] = spec.default
    mechanism, skipped = None, []
    if invalid & {s.name for s in parameter_specs(name)}:
        skipped.append('the geometry and the node settings that depend on it')
    else:
        try:
            mechanism = mechanism_from_parameters(values)
        except (ConfigError, ValueError) as err:
            problems.append(Problem.of(err))
            skipped.append('the node settings that depend on the geometry (FK tracker, '
                           'dynamics model and mass properties)')
    if mechanism is not None:
        for module_node, module in modules.items():
            check = getattr(module, 'check', None)
            if check is None:
                continue
            if {s.name for s in node_specs(module, name)} & invalid:
                skipped.append(f'the {module_node} settings that depend on the invalid ones')
                continue
            prefix = '' if node is not None else f'{module_node}: '
            problems += [p.prefixed(prefix) for p in check(values, mechanism)]
    return Checked(tuple(problems), tuple(unknown), values, mechanism, tuple(skipped))


def summary(checked: Checked) -> str:
    """Return the problems of a refused parameter set as one line (a node's FATAL)."""
    count = len(checked.problems)
    text = '; '.join(checked.problems)
    if count > 1:
        text = f'{count} problems with the parameters: {text}'
    if checked.unknown:
        text += f' ({UNKNOWN_HINT})'
    return text
