#!/usr/bin/python3
"""Writes demo.csv: ten seconds of the three props at 30 Hz, as a tracker would record them.
The head turns 30 degrees left and right about the vertical, the cutting plate sweeps from
40 mm anterior to 40 mm posterior of the centre, the wand circles the head. Poses are in mm
relative to the volume's centre (LPS), quaternions w x y z."""
import math

rows = ["time_s,prop,tx,ty,tz,qw,qx,qy,qz,status"]
for i in range(301):
    t = i / 30.0
    yaw = math.radians(30.0) * math.sin(2 * math.pi * t / 10.0)
    rows.append(f"{t:.6f},head,0,0,0,{math.cos(yaw / 2):.12f},0,0,{math.sin(yaw / 2):.12f},valid")
    y = -40.0 + 80.0 * t / 10.0
    rows.append(f"{t:.6f},plane,0,{y:.6f},0,1,0,0,0,valid")
    a = 2 * math.pi * t / 5.0
    rows.append(f"{t:.6f},wand,{110 * math.cos(a):.6f},{-110 * math.sin(a):.6f},60,1,0,0,0,valid")
with open(__file__.rsplit("/", 1)[0] + "/demo.csv", "w") as f:
    f.write("\n".join(rows) + "\n")
print("wrote demo.csv")
