#!/usr/bin/env python3
"""Writes rbkairos_panda.urdf, an independent URDF rendering of
robots/rbkairos_panda.yaml used to cross-check the YAML (modified DH) and URDF
readers. Each MDH row becomes a URDF joint origin with
xyz = (a, -d sin(alpha), d cos(alpha)), rpy = (alpha, 0, 0), axis z."""
import math, pathlib, yaml

here = pathlib.Path(__file__).resolve().parent
robot = yaml.safe_load((here / "../../robots/rbkairos_panda.yaml").read_text())

def num(v):
    if isinstance(v, (int, float)): return float(v)
    return float(eval(v.replace("pi", "math.pi")))

def inertial(d, indent="    "):
    c = [num(x) for x in d["com"]]; I = [num(x) for x in d["inertia"]]
    return (f'{indent}<inertial><origin xyz="{c[0]} {c[1]} {c[2]}" rpy="0 0 0"/><mass value="{num(d["mass"])}"/>'
            f'<inertia ixx="{I[0]}" ixy="{I[1]}" ixz="{I[2]}" iyy="{I[3]}" iyz="{I[4]}" izz="{I[5]}"/></inertial>\n')

out = ['<?xml version="1.0"?>\n<robot name="rbkairos_panda_urdf">\n', '  <link name="world"/>\n']
h = num(robot["base"]["height"])
out.append('  <link name="base_x_link"/>\n  <link name="base_y_link"/>\n')
out.append(f'  <joint name="base_x" type="prismatic"><parent link="world"/><child link="base_x_link"/>'
           f'<origin xyz="0 0 {h}" rpy="0 0 0"/><axis xyz="1 0 0"/>'
           '<limit lower="-100" upper="100" effort="1000" velocity="2"/></joint>\n')
out.append('  <joint name="base_y" type="prismatic"><parent link="base_x_link"/><child link="base_y_link"/>'
           '<origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/>'
           '<limit lower="-100" upper="100" effort="1000" velocity="2"/></joint>\n')
out.append('  <link name="chassis">\n' + inertial(robot["base"]["inertial"]) + '  </link>\n')
out.append('  <joint name="base_yaw" type="continuous"><parent link="base_y_link"/><child link="chassis"/>'
           '<origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/></joint>\n')
for w in robot["base"]["wheels"]:
    p = [num(x) for x in w["position"]]
    out.append(f'  <link name="{w["name"]}">\n' + inertial(w["inertial"]) + '  </link>\n')
    out.append(f'  <joint name="{w["name"]}_fixed" type="fixed"><parent link="chassis"/><child link="{w["name"]}"/>'
               f'<origin xyz="{p[0]} {p[1]} {p[2]}" rpy="0 0 0"/></joint>\n')
arm = robot["arm"]
m = arm["mount"]; mx = [num(x) for x in m["xyz"]]; mr = [num(x) for x in m["rpy"]]
out.append('  <link name="panda_link0"/>\n')
out.append(f'  <joint name="mount" type="fixed"><parent link="chassis"/><child link="panda_link0"/>'
           f'<origin xyz="{mx[0]} {mx[1]} {mx[2]}" rpy="{mr[0]} {mr[1]} {mr[2]}"/></joint>\n')
parent = "panda_link0"
for j in arm["joints"]:
    a, d, al = num(j["dh"]["a"]), num(j["dh"]["d"]), num(j["dh"]["alpha"])
    L = j["limits"]
    out.append(f'  <link name="{j["link"]}">\n' + inertial(j["inertial"]) + '  </link>\n')
    out.append(f'  <joint name="{j["name"]}" type="revolute"><parent link="{parent}"/><child link="{j["link"]}"/>'
               f'<origin xyz="{a} {-d * math.sin(al)} {d * math.cos(al)}" rpy="{al} 0 0"/><axis xyz="0 0 1"/>'
               f'<limit lower="{L["q_min"]}" upper="{L["q_max"]}" effort="{L["tau_max"]}" velocity="{L["qd_max"]}"/>'
               '</joint>\n')
    parent = j["link"]
out.append('  <link name="panda_flange"/>\n  <joint name="flange" type="fixed"><parent link="panda_link7"/>'
           '<child link="panda_flange"/><origin xyz="0 0 0.107" rpy="0 0 0"/></joint>\n')
hand = robot["frames"][0]
out.append('  <link name="panda_hand">\n' + inertial(hand["inertial"]) + '  </link>\n')
out.append('  <joint name="hand" type="fixed"><parent link="panda_flange"/><child link="panda_hand"/>'
           f'<origin xyz="0 0 0" rpy="0 0 {-math.pi / 4}"/></joint>\n')
out.append('  <link name="panda_tcp"/>\n  <joint name="tcp" type="fixed"><parent link="panda_hand"/>'
           '<child link="panda_tcp"/><origin xyz="0 0 0.1034" rpy="0 0 0"/></joint>\n')
out.append('</robot>\n')
(here / "rbkairos_panda.urdf").write_text("".join(out))
