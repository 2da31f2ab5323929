"""Reads a launch_ros launch file with ROS 2's own launch library, without launch_ros.

Run by tests/python/test_colcon_package.py through ../shared/tools/ros2_launch/ros2-launch
(launch and launch_xml of Humble or Jazzy, ament_index_python; launch_ros needs rclpy and is
not there):

    ros2-launch jazzy tests/python/launch_ros_capture.launch.py \\
        capture_file:=FILE.launch.xml capture_out:=OUT.json [name:=value ...]

FILE is included with the launch arguments given, so its `<arg>` defaults, `<let>`,
`$(var ...)`, `$(eval ...)`, `$(dirname)`, `if` / `unless` and `<include>` are ROS 2's own
code. Two launch_ros pieces are stood in for here, after launch_ros/actions/node.py and
launch_ros/substitutions/find_package.py (Humble's and Jazzy's are the same):

- `$(find-pkg-share PKG)`: ament_index_python's get_package_share_directory(PKG) (the ament
  index on AMENT_PREFIX_PATH), as launch_ros's FindPackageShare;
- `<node>`: each one that its condition lets run is written to OUT as JSON, nothing is
  started: `pkg`, `exec`, `name`, `exec_name`, the executable launch_ros would run
  (ExecutableInPackage: `exec` on PATH=<package prefix>/lib/<pkg>, null when not there), the
  `<param>` children in order (`from` -> ["file", PATH]; `name`/`value` -> ["param", NAME,
  VALUE]), the `<remap>` children (["from", "to"]) and `ns`, the namespace launch_ros
  passes as `-r __ns:=NS` (launch_ros/actions/node.py: the `namespace` attribute prefixed
  with a `<push-ros-namespace>` one when relative, made absolute; null when neither is
  given). launch_ros turns these, in this order, into `--ros-args -r __node:=NAME
  -r __ns:=NS --params-file ... -r from:=to`. Any other attribute or child of `<node>`
  (args, ros_args, nested or typed params) is refused, so that nothing the file says goes
  unchecked.
"""

from __future__ import annotations

import json
import os
import shutil
from typing import List, Optional

from ament_index_python.packages import get_package_prefix, get_package_share_directory
from launch import Action, LaunchContext, LaunchDescription, Substitution
from launch.actions import IncludeLaunchDescription, OpaqueFunction
from launch.frontend import Entity, expose_action, expose_substitution
from launch.launch_description_sources import AnyLaunchDescriptionSource
from launch.utilities import perform_substitutions

NODES: List[dict] = []


@expose_substitution('find-pkg-share')
class FindPackageShare(Substitution):
    """`$(find-pkg-share PKG)`: the share directory of PKG in the ament index."""

    def __init__(self, package) -> None:
        super().__init__()
        self.package = package

    @classmethod
    def parse(cls, data):
        if len(data) != 1:
            raise TypeError('find-pkg-share takes exactly one argument (the package)')
        return cls, {'package': data[0]}

    def describe(self) -> str:
        return f'FindPackageShare({self.package})'

    def perform(self, context: LaunchContext) -> str:
        return get_package_share_directory(perform_substitutions(context, self.package))


@expose_action('node')
class CapturedNode(Action):
    """A launch_ros `<node>`, recorded instead of started."""

    def __init__(self, *, package, executable, name=None, exec_name=None, namespace=None,
                 params=(), remaps=(), **kwargs) -> None:
        super().__init__(**kwargs)
        self.package, self.executable, self.name, self.exec_name = (
            package, executable, name, exec_name)
        self.namespace = namespace
        self.params, self.remaps = list(params), list(remaps)

    @classmethod
    def parse(cls, entity, parser):
        _, kwargs = super().parse(entity, parser)  # if / unless
        kwargs['package'] = parser.parse_substitution(entity.get_attr('pkg'))
        kwargs['executable'] = parser.parse_substitution(entity.get_attr('exec'))
        for attr, key in (('name', 'name'), ('exec_name', 'exec_name'),
                          ('namespace', 'namespace')):
            value = entity.get_attr(attr, optional=True)
            if value is not None:
                kwargs[key] = parser.parse_substitution(value)
        params = []
        for p in entity.get_attr('param', data_type=List[Entity], optional=True) or []:
            source = p.get_attr('from', optional=True)
            if source is not None:
                params.append(('file', parser.parse_substitution(source)))
            else:
                params.append(('param', parser.parse_substitution(p.get_attr('name')),
                               parser.parse_substitution(p.get_attr('value'))))
            p.assert_entity_completely_parsed()
        remaps = []
        for r in entity.get_attr('remap', data_type=List[Entity], optional=True) or []:
            remaps.append((parser.parse_substitution(r.get_attr('from')),
                           parser.parse_substitution(r.get_attr('to'))))
            r.assert_entity_completely_parsed()
        kwargs['params'], kwargs['remaps'] = params, remaps
        return cls, kwargs

    def execute(self, context: LaunchContext):
        def sub(s) -> Optional[str]:
            return None if s is None else perform_substitutions(context, s)

        package, executable = sub(self.package), sub(self.executable)
        # launch_ros's rule: a relative namespace goes under <push-ros-namespace>'s
        # (launch configuration ros_namespace), and the result is made absolute.
        ns, base = sub(self.namespace), context.launch_configurations.get('ros_namespace')
        if ns is None:
            ns = base
        elif base and not ns.startswith('/'):
            ns = base.rstrip('/') + '/' + ns
        if ns is not None:
            ns = ns.rstrip('/')
            ns = ns if ns.startswith('/') else '/' + ns
        libexec = os.path.join(get_package_prefix(package), 'lib', package)
        NODES.append({
            'pkg': package, 'exec': executable, 'name': sub(self.name),
            'exec_name': sub(self.exec_name), 'ns': ns,
            'resolved': shutil.which(executable, path=libexec) if os.path.isdir(libexec) else None,
            'params': [[kind] + [sub(x) for x in rest] for kind, *rest in self.params],
            'remaps': [[sub(a), sub(b)] for a, b in self.remaps],
        })
        return None


def _write(context: LaunchContext):
    with open(context.launch_configurations['capture_out'], 'w') as f:
        json.dump(NODES, f, indent=1)


def generate_launch_description() -> LaunchDescription:
    return LaunchDescription([
        OpaqueFunction(function=lambda context: [IncludeLaunchDescription(
            AnyLaunchDescriptionSource(context.launch_configurations['capture_file']))]),
        OpaqueFunction(function=_write),
    ])
