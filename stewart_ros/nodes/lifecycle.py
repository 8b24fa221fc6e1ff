# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Managed (lifecycle) variants of the suite's nodes: one mechanism for every node.

``managed_class(IKNode)`` is ``ManagedIKNode``, an rclpy lifecycle node
(:class:`rclpy.lifecycle.LifecycleNodeMixin`) whose configure step runs ``IKNode.__init__``
itself: the start-up of the unmanaged node, the same code, not a copy. The class sits
between the node class and :class:`rclpy.node.Node` (:class:`_NodeOnce`), so the node's
``super().__init__(name, **kwargs)`` creates the rcl node when the managed node is created
and does nothing when configure runs the rest of ``__init__`` (the gate, the parameters,
the core, ``create_interfaces()``).

States (``docs/nodes.md#managed-nodes``):

* **unconfigured**: the rcl node with rclpy's parameter services and the lifecycle
  services, nothing else. The parameters the next configure gets are the node's parameters
  now: those it was started with (params file, ``-p``, ``parameter_overrides``), declared
  without type or checks so that ``ros2 param get/set`` reach them, and any set since
  (undeclared names are accepted in this state only; ``managed`` is read-only).
* **configure**: those values become the node's parameter overrides and the node's
  ``__init__`` runs. A refusal (:class:`~stewart_ros.nodes.declare.StartupError`, or rclpy
  refusing a value) is logged as an error with the text of the unmanaged start's FATAL
  line, everything created is destroyed, and the transition fails back to unconfigured
  with the values still settable.
* **inactive**: every entity exists. Publishers are lifecycle publishers (they drop what is
  published while not active) except ``/diagnostics`` and the topics the node class lists
  in ``INACTIVE_OUTPUTS`` (answers to queries); subscriptions not listed in
  ``INACTIVE_INPUTS`` drop their messages (counted) while not active, so no command input
  changes the node's state while it cannot command. Timers run: what they publish on a
  lifecycle publisher is dropped; services answer.
* **active**: the unmanaged node; ``on_activated()`` runs first if the node has it (to send
  again what a lifecycle publisher dropped while inactive, e.g. a latched static transform).
* **deactivate**: ``prepare_to_deactivate()`` first, if the node has it (a text refuses the
  transition: logged, FAILURE, the node stays active; None lets it proceed), then inputs and
  lifecycle publishers stop at once, in the same callback.
* **cleanup**: the node's ``release()`` runs if it has one (a worker thread stops), then
  every entity, parameter, parameter callback and attribute the configure step created is
  destroyed; the values (with the changes made at runtime) are settable again.
* **shutdown** (from any state; also when the node is destroyed, SIGINT included): as
  cleanup, to finalized.

Every status on ``/diagnostics`` carries ``lifecycle_state`` (:meth:`lifecycle_values`) and
says the state in its message when the node is not active; a status goes out at each
transition to inactive or active.
"""

import functools

from rcl_interfaces.msg import ParameterDescriptor
from rclpy.exceptions import ParameterException
from rclpy.lifecycle import LifecycleNodeMixin, TransitionCallbackReturn
from rclpy.node import Node
from rclpy.parameter import Parameter

from stewart_ros.core.params import MANAGED_PARAMETER
from stewart_ros.nodes.configure_step import ConfigureStep, forget_parameter
from stewart_ros.nodes.declare import startup_failure, StartupError
from stewart_ros.nodes.specs import default_node_name
from stewart_ros.nodes.spin import describe_exception

SUCCESS = TransitionCallbackReturn.SUCCESS
FAILURE = TransitionCallbackReturn.FAILURE
#: Published in every state a node is configured in (its status).
DIAGNOSTICS = '/diagnostics'
#: Parameters that rclpy declares and keeps itself, in every state.
RCLPY_PARAMETERS = frozenset({'use_sim_time'})


class _NodeOnce(Node):
    """The rcl node, created once: a second ``__init__`` (configure) does nothing."""

    def __init__(self, node_name, **kwargs):
        if not getattr(self, '_node_created', False):
            self._node_created = True
            super().__init__(node_name, **kwargs)


class ManagedNodeMixin(LifecycleNodeMixin):
    """
    The lifecycle of a suite node; :func:`managed_class` puts it above the node class.

    :param kwargs: the node class's keyword arguments (``context``, ``namespace``,
        ``parameter_overrides``...), given to ``Node`` now and to the node's ``__init__``
        at each configure.
    """

    #: The node class this variant manages (set by :func:`managed_class`).
    managed_node_class = None

    def __init__(self, **kwargs):
        cls = self.managed_node_class
        self._lifecycle_kwargs = kwargs
        self._lifecycle_building = False        # read by create_publisher from here on
        _NodeOnce.__init__(self, default_node_name(cls), **kwargs)
        LifecycleNodeMixin.__init__(self)
        service = self._service_change_state
        service.callback = functools.partial(self._change_state, service.callback)
        self._lifecycle_label = 'unconfigured'
        self._lifecycle_active = False
        self._lifecycle_built = None
        self._lifecycle_ignored = 0
        self._inactive_inputs = frozenset(getattr(cls, 'INACTIVE_INPUTS', ()))
        self._inactive_outputs = frozenset(getattr(cls, 'INACTIVE_OUTPUTS', ())) | {DIAGNOSTICS}
        given = {n: p for n, p in self._parameter_overrides.items() if n not in RCLPY_PARAMETERS}
        given[MANAGED_PARAMETER.name] = Parameter(MANAGED_PARAMETER.name, value=True)
        self._lifecycle_given = given
        self._configured_values = {}
        self._expose_given()
        self.get_logger().info('managed node, unconfigured: configure it through its '
                               'change_state service')

    # --- what the diagnostics and the node's code read -------------------------------------

    @property
    def lifecycle_state(self) -> str:
        """Return the label of the state the node is in (or going to, in a transition)."""
        return self._lifecycle_label

    @property
    def commanding(self) -> bool:
        """Tell whether the node is active (its commands go out)."""
        return self._lifecycle_active

    def lifecycle_values(self) -> dict:
        """Return the diagnostic values of the lifecycle (the state, inputs dropped)."""
        return {'lifecycle_state': self._lifecycle_label,
                'inputs_ignored_while_inactive': self._lifecycle_ignored}

    # --- entities created while configuring ------------------------------------------------

    def create_publisher(self, msg_type, topic, qos_profile, **kwargs):
        """Create a publisher; while configuring, a lifecycle one unless it answers queries."""
        if self._lifecycle_building and topic not in self._inactive_outputs:
            return self.create_lifecycle_publisher(msg_type, topic, qos_profile, **kwargs)
        return super().create_publisher(msg_type, topic, qos_profile, **kwargs)

    def create_subscription(self, msg_type, topic, callback, qos_profile, **kwargs):
        """Create a subscription; while configuring, one that drops inputs while inactive."""
        if self._lifecycle_building and topic not in self._inactive_inputs:
            callback = self._while_active(callback)
        return super().create_subscription(msg_type, topic, callback, qos_profile, **kwargs)

    def _while_active(self, callback):
        @functools.wraps(callback)          # keeps the signature rclpy inspects
        def while_active(*args):
            if self._lifecycle_active:
                return callback(*args)
            self._lifecycle_ignored += 1
            return None
        return while_active

    # --- the parameters of the unconfigured state ------------------------------------------

    def _expose_given(self) -> None:
        """Declare the values for the next configure as untyped parameters; accept new ones."""
        self._allow_undeclared_parameters = True
        for name, param in self._lifecycle_given.items():
            if param.type_ == Parameter.Type.NOT_SET or self.has_parameter(name):
                continue                # an empty list: no type to declare it with
            self.declare_parameter(name, param.value, ParameterDescriptor(
                dynamic_typing=True, read_only=name == MANAGED_PARAMETER.name),
                ignore_override=True)

    def _take_given(self) -> dict:
        """Undeclare the unconfigured state's parameters; make them the overrides."""
        given = {n: p for n, p in self._lifecycle_given.items()
                 if p.type_ == Parameter.Type.NOT_SET and not self.has_parameter(n)}
        for name in list(self._parameters):
            if name not in RCLPY_PARAMETERS:
                given[name] = self._parameters[name]
                forget_parameter(self, name)
        self._allow_undeclared_parameters = False
        kept = {n: p for n, p in self._parameter_overrides.items() if n in RCLPY_PARAMETERS}
        self._parameter_overrides = {**kept, **given}
        return given

    def _carried_values(self) -> dict:
        """Return the given values updated with the parameters changed at runtime."""
        given = dict(self._lifecycle_given)
        for name, param in self._parameters.items():
            if name in RCLPY_PARAMETERS:
                continue
            if name in given or self._configured_values.get(name) != param.value:
                given[name] = param
        return given

    # --- transitions -----------------------------------------------------------------------

    def _change_state(self, change_state, request, response):
        """Refuse, with the reason, a transition the state has not (rclpy would raise)."""
        wanted = request.transition
        available = self._state_machine.available_transitions
        if not any(t[1] == wanted.label if wanted.label else t[0] == wanted.id
                   for t in available):
            what = repr(wanted.label) if wanted.label else f'id {wanted.id}'
            self.get_logger().warning(
                f'transition {what} refused in state {self._state_machine.current_state[1]}; '
                f'available: {", ".join(f"{t[1]} (id {t[0]})" for t in available) or "none"}')
            response.success = False
            return response
        return change_state(request, response)

    def on_configure(self, state) -> TransitionCallbackReturn:
        """Run the node's start-up on the parameters set now; refuse as its start-up does."""
        self._lifecycle_given = self._take_given()
        built = self._lifecycle_built = ConfigureStep(self)
        self._lifecycle_building = True
        refusal = None
        try:
            self.managed_node_class.__init__(self, **self._lifecycle_kwargs)
        except (StartupError, ParameterException) as err:
            refusal = startup_failure(err)
        except Exception as err:        # noqa: B902 - a bug must not leave half a node
            refusal = f'configure failed: {describe_exception(err)}'
        finally:
            self._lifecycle_building = False
            built.close()
        if refusal is not None:
            self.get_logger().error(refusal)
            self._unbuilt('unconfigured', 'still unconfigured: set the parameters and '
                          'configure again')
            return FAILURE
        self._configured_values = {n: p.value for n, p in self._parameters.items()}
        return self._entered('inactive', 'configured: inactive (queries answered, nothing '
                             'commanded)')

    def on_activate(self, state) -> TransitionCallbackReturn:
        """Let the lifecycle publishers and the inputs through: the node commands."""
        result = LifecycleNodeMixin.on_activate(self, state)
        if result != SUCCESS:
            return result
        self._lifecycle_active = True
        activated = getattr(self, 'on_activated', None)
        if activated is not None:       # e.g. a latched message dropped while inactive
            activated()
        return self._entered('active', 'active: commanding')

    def on_deactivate(self, state) -> TransitionCallbackReturn:
        """Stop commanding at once, unless ``prepare_to_deactivate()`` refuses."""
        prepare = getattr(self, 'prepare_to_deactivate', None)
        refusal = prepare() if prepare is not None else None
        if refusal:
            self.get_logger().warning(f'deactivation refused: {refusal}; still active')
            return FAILURE
        self._lifecycle_active = False
        LifecycleNodeMixin.on_deactivate(self, state)
        return self._entered('inactive', 'deactivated: inactive (nothing commanded)')

    def on_cleanup(self, state) -> TransitionCallbackReturn:
        """Destroy what configure created; the parameters are settable again."""
        self._lifecycle_given = self._carried_values()
        return self._unbuilt('unconfigured', 'cleaned up: unconfigured')

    def on_shutdown(self, state) -> TransitionCallbackReturn:
        """Destroy what configure created (from any state): finalized."""
        return self._unbuilt('finalized', 'shut down: finalized')

    def on_error(self, state) -> TransitionCallbackReturn:
        """After an exception in a transition: back to unconfigured, nothing left built."""
        return self._unbuilt('unconfigured', 'error in a transition: back to unconfigured')

    def _unbuilt(self, label: str, text: str) -> TransitionCallbackReturn:
        """Stop commanding, destroy what configure created, settle in ``label``."""
        self._lifecycle_active = False
        self._teardown()
        if label == 'unconfigured':
            self._expose_given()
        self._lifecycle_label = label
        self.get_logger().info(text)
        return SUCCESS

    def _entered(self, label: str, text: str) -> TransitionCallbackReturn:
        self._lifecycle_label = label
        self.get_logger().info(text)
        publish = getattr(self, '_publish_diagnostics', None)
        if publish is not None:
            try:
                publish()
            except Exception as err:    # noqa: B902 - a status must not fail the transition
                self.get_logger().error(f'status not published: {describe_exception(err)}')
        return SUCCESS

    def _teardown(self) -> None:
        built, self._lifecycle_built = self._lifecycle_built, None
        if built is not None:
            release = getattr(self, 'release', None)
            if release is not None:         # what the node runs beyond entities (threads)
                release()
            built.destroy()

    def destroy_node(self):
        """Shut down (unless finalized), then destroy the node."""
        if self._lifecycle_label != 'finalized' and self.context.ok():
            try:
                self.trigger_shutdown()
            except Exception as err:    # noqa: B902 - destroying must go on
                self.get_logger().error(f'shutdown failed: {describe_exception(err)}')
        super().destroy_node()


@functools.cache
def managed_class(node_class) -> type:
    """Return the managed variant of a node class (``IKNode`` -> ``ManagedIKNode``)."""
    return type(f'Managed{node_class.__name__}', (ManagedNodeMixin, node_class, _NodeOnce), {
        'managed_node_class': node_class, '__module__': node_class.__module__,
        '__doc__': f'{node_class.__doc__} Managed (lifecycle) variant.'})
