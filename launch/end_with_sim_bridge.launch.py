"""Ends the launch when the sim_bridge process exits (included by merge.launch.xml and
lane_change.launch.xml of this directory, the launch_ros form).

sim_bridge ends by itself once the scenario has run (max_run_s); the other nodes would wait
for its clock for ever. Humble's XML frontend has no `on_exit` attribute (Jazzy's has), so
this handler does it, with the `launch` API both distros share: any process of the launch
named `sim_bridge` (the `exec_name` of sim_bridge's `<node>`) that exits emits Shutdown, and
launch then stops every other node (SIGINT; the recorder finishes its bag). The exit status
of the launch is 0 either way: sim_bridge's own status is in launch's log.
"""

from __future__ import annotations

from launch import LaunchDescription
from launch.actions import EmitEvent, ExecuteProcess, RegisterEventHandler
from launch.event_handlers import OnProcessExit
from launch.events import Shutdown

# launch names a process NAME-<n> (n counts every process of the launch).
PROCESS = 'sim_bridge'


def is_sim_bridge(action) -> bool:
    if not isinstance(action, ExecuteProcess):
        return False
    details = action.process_details  # set once the process started
    return details is not None and details['name'].rsplit('-', 1)[0] == PROCESS


def generate_launch_description() -> LaunchDescription:
    return LaunchDescription([
        RegisterEventHandler(OnProcessExit(
            target_action=is_sim_bridge,
            on_exit=[EmitEvent(event=Shutdown(reason=f'{PROCESS} ended'))])),
    ])
