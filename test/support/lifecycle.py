# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""A lifecycle manager's view of nodes: their ``change_state``/``get_state`` services."""

from lifecycle_msgs.msg import Transition
from lifecycle_msgs.srv import ChangeState, GetState
from rcl_interfaces.srv import SetParameters
from rclpy.parameter import Parameter

#: The transitions of the in-order walk, and the state each leads to.
WALK = [('configure', 'inactive'), ('activate', 'active'), ('deactivate', 'inactive'),
        ('cleanup', 'unconfigured'), ('configure', 'inactive'), ('activate', 'active'),
        ('shutdown', 'finalized')]


class LifecycleClient:
    """
    Calls the lifecycle and parameter services of nodes from the probe of a RosHarness.

    :param ros: a :class:`support.ros_harness.RosHarness` (its probe node and executor).
    """

    def __init__(self, ros):
        self.ros = ros
        self._clients = {}

    def _call(self, srv_type, name: str, request, timeout: float):
        client = self._clients.get(name)
        if client is None:
            client = self._clients[name] = self.ros.probe.create_client(srv_type, name)
        assert self.ros.wait_for(client.service_is_ready, timeout), f'{name}: no service'
        future = client.call_async(request)
        assert self.ros.wait_for(future.done, timeout), f'{name}: no answer'
        return future.result()

    def change(self, node: str, label: str = '', transition_id: int = 0,
               timeout: float = 10.0) -> bool:
        """Ask ``node`` (its full name) for a transition by label (or id); True on success."""
        request = ChangeState.Request(transition=Transition(id=transition_id, label=label))
        return self._call(ChangeState, f'{node}/change_state', request, timeout).success

    def state(self, node: str, timeout: float = 5.0) -> str:
        """Return the label of the state ``node`` is in."""
        return self._call(GetState, f'{node}/get_state', GetState.Request(),
                          timeout).current_state.label

    def set_parameters(self, node: str, timeout: float = 5.0, **values) -> list:
        """Set parameters through the node's parameter service; return the results."""
        request = SetParameters.Request(parameters=[
            Parameter(name, value=value).to_parameter_msg() for name, value in values.items()])
        return self._call(SetParameters, f'{node}/set_parameters', request, timeout).results
