#!/usr/bin/env python3
"""Writes a mecanum robot with an arm of N revolute joints in a chain, as an
omniwbc robot file (.yaml) or a URDF (.urdf), to measure the readers' cost
against the model size (docs/reliability.md, "Reader limits").

    scripts/gen_chain.py N out.yaml|out.urdf [--reverse]

--reverse lists the YAML rows after the first one tip first (each naming its
parent), the worst order for a reader that sorts the rows.
"""
import sys


def yaml_chain(n, reverse):
    rows = []
    for i in range(n):
        parent = f"\n      parent: l{i - 1}" if (reverse and i > 0) else ""
        rows.append(f"""    - name: j{i}
      link: l{i}{parent}
      type: revolute
      dh: {{a: 0.01, d: 0.01, alpha: 0.1, theta: 0}}
      limits: {{q_min: -1, q_max: 1, qd_max: 1, tau_max: 10}}
      inertial: {{mass: 0.01, com: [0, 0, 0], inertia: [1e-4, 0, 0, 1e-4, 0, 1e-4]}}""")
    if reverse:  # the first row (its parent is A) stays first
        rows = rows[:1] + rows[:0:-1]
    return f"""format: omniwbc-robot/1
name: chain_{n}
gravity: [0, 0, -9.81]
base:
  name: chassis
  height: 0.3
  inertial: {{mass: 100, com: [0, 0, 0], inertia: [1, 0, 0, 1, 0, 1]}}
  wheels:
    - {{name: w1, position: [0.2, 0.2, -0.2], radius: 0.1, roller_angle: -pi/4}}
    - {{name: w2, position: [0.2, -0.2, -0.2], radius: 0.1, roller_angle: pi/4}}
    - {{name: w3, position: [-0.2, -0.2, -0.2], radius: 0.1, roller_angle: -pi/4}}
    - {{name: w4, position: [-0.2, 0.2, -0.2], radius: 0.1, roller_angle: pi/4}}
arm:
  name: arm_base
  convention: modified_dh
  mount: {{xyz: [0, 0, 0.3], rpy: [0, 0, 0]}}
  joints:
{chr(10).join(rows)}
  flange: {{name: flange, xyz: [0, 0, 0], rpy: [0, 0, 0]}}
  tool: {{name: tool, xyz: [0, 0, 0.1], rpy: [0, 0, 0]}}
"""


def urdf_chain(n):
    inertial = ('<inertial><mass value="0.01"/>'
                '<inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial>')
    out = ['<?xml version="1.0"?>', f'<robot name="chain_{n}">', '<link name="world"/>']
    links = ["sx", "sy", "chassis"] + [f"l{i}" for i in range(n)]
    for name in links:
        out.append(f'<link name="{name}">{inertial}</link>')
    base = [("base_x", "prismatic", "1 0 0"), ("base_y", "prismatic", "0 1 0"), ("base_yaw", "continuous", "0 0 1")]
    limit = '<limit lower="-100" upper="100" effort="1000" velocity="1"/>'
    parent = "world"
    for k, (name, kind, axis) in enumerate(base):
        origin = '<origin xyz="0 0 0.3"/>' if k == 0 else ""
        out.append(f'<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{links[k]}"/>'
                   f'{origin}<axis xyz="{axis}"/>{limit if kind == "prismatic" else ""}</joint>')
        parent = links[k]
    for i in range(n):
        out.append(f'<joint name="j{i}" type="revolute"><parent link="{parent}"/><child link="l{i}"/>'
                   '<origin xyz="0.01 0 0.01" rpy="0.1 0 0"/><axis xyz="0 0 1"/>'
                   '<limit lower="-1" upper="1" effort="10" velocity="1"/></joint>')
        parent = f"l{i}"
    out.append("</robot>")
    return "\n".join(out) + "\n"


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    n, path = int(sys.argv[1]), sys.argv[2]
    text = urdf_chain(n) if path.endswith((".urdf", ".xml")) else yaml_chain(n, "--reverse" in sys.argv[3:])
    with open(path, "w") as f:
        f.write(text)


if __name__ == "__main__":
    main()
