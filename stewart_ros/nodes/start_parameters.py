# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
The parameters a node will start with, read before it is created (``managed``).

Whether a node runs managed must be known before it exists: a lifecycle node is another
class. Which parameters a node gets is rcl's business (the ``/**``, ``name`` and
``/namespace/name`` sections of every params file, wildcards, ``-p`` arguments, the node and
namespace remaps); re-implementing that matching would be a second, diverging copy. So
:func:`start_parameters` asks rcl itself: it creates a bare rcl node (no rosout, no
services, no publishers) under the name and namespace the node will have, reads the
overrides rcl resolved for it, exactly what ``Node.__init__`` reads, and destroys it before
the node is created (so the name is never taken twice; a graph monitor may see it for a
moment). ``parameter_overrides`` given to the constructor come on top, as in rclpy.
"""

from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy
from rclpy.parameter import Parameter
from rclpy.utilities import get_default_context

from stewart_ros.core.params import MANAGED_PARAMETER


def start_parameters(node_name: str, *, context=None, namespace=None, cli_args=None,
                     use_global_arguments: bool = True, parameter_overrides=None) -> dict:
    """
    Return the parameter overrides a node of that name would start with: name -> Parameter.

    :param node_name: the node's name before remapping (``ik_node``).
    :param context: the rclpy context (default: the global one, initialised).
    :param namespace: the namespace given to the constructor, if any.
    :param cli_args: the node's own arguments, as given to the constructor.
    :param parameter_overrides: the constructor's overrides (they win, as in rclpy).
    """
    context = get_default_context() if context is None else context
    with context.handle:
        probe = _rclpy.Node(node_name, namespace or '', context.handle, cli_args,
                            use_global_arguments, False)
    try:
        with probe:
            params = probe.get_parameters(Parameter)
    finally:
        probe.destroy_when_not_in_use()
    params.update({p.name: p for p in parameter_overrides or ()})
    return params


def wants_managed(node_name: str, **node_kwargs) -> bool:
    """
    Tell whether the node is to start managed: ``managed`` is the boolean true.

    Any other value (``1``, ``'yes'``) starts the node unmanaged, whose start-up gate then
    refuses it with the reason, as for every parameter.

    :param node_kwargs: the constructor's keyword arguments that rcl reads
        (``context``, ``namespace``, ``cli_args``, ``use_global_arguments``,
        ``parameter_overrides``); others are ignored.
    """
    keys = ('context', 'namespace', 'cli_args', 'use_global_arguments', 'parameter_overrides')
    param = start_parameters(node_name, **{k: v for k, v in node_kwargs.items()
                                           if k in keys}).get(MANAGED_PARAMETER.name)
    return param is not None and param.type_ == Parameter.Type.BOOL and param.value is True
