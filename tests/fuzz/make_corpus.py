#!/usr/bin/env python3
"""Writes the seed corpora under tests/fuzz/corpus/<reader>/: small valid files of every format
the readers accept, so that the fuzzers start from deep inside the parsers. The scenario and
campaign seeds are copies of experiments/; the rest is generated here. Re-run after a format
changes: python3 tests/fuzz/make_corpus.py"""
import json
import math
import pathlib
import shutil
import struct

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parent.parent
CORPUS = HERE / "corpus"


def put(reader, name, data):
    d = CORPUS / reader
    d.mkdir(parents=True, exist_ok=True)
    (d / name).write_bytes(data if isinstance(data, bytes) else data.encode())


def scenarios():
    for p in sorted((ROOT / "experiments").glob("*/scenario.yaml")):
        put("scenario", p.parent.name + ".yaml", p.read_bytes())
    put("scenario", "minimal.yaml", "name: minimal\nwaypoints:\n  - [1, 0, 1, 0]\n")


def campaigns():
    for p in sorted((ROOT / "experiments").glob("*/campaign.yaml")):
        put("campaign", p.parent.name + ".yaml", p.read_bytes())


def model_files():
    ch = "".join(f"  {c}: {{stiffness: {k}, damping: {d}, stiffness_se: 0.01}}\n"
                 for c, k, d in [("x", 1.2, 2.1), ("y", 1.1, 2.0), ("z", 2.0, 3.1),
                                 ("heading", 0.9, 1.5)])
    put("model_file", "model.yaml", "# wayguide identify\nchannels:\n" + ch + "rho: 0.4\n")
    put("model_file", "no_rho.yaml", "channels:\n" + ch)


def ulog_message(kind, body):
    return struct.pack("<HB", len(body), ord(kind)) + body


def ulog():
    out = b"ULog\x01\x12\x35" + bytes([1]) + struct.pack("<Q", 1000)
    out += ulog_message("B", bytes(16) + struct.pack("<QQQ", 0, 0, 0))
    key = b"char[5] sys_name"
    out += ulog_message("I", bytes([len(key)]) + key + b"PX4v1")
    key = b"float MPC_XY_VEL_MAX"
    out += ulog_message("P", bytes([len(key)]) + key + struct.pack("<f", 12.0))
    out += ulog_message("F", b"vec3:float[3] v;")
    out += ulog_message("F", b"vehicle_local_position:uint64_t timestamp;float x;float y;float z;"
                             b"float vx;float vy;float vz;float heading;vec3 acc;uint8_t[2] _padding0;")
    out += ulog_message("F", b"vehicle_local_position_setpoint:uint64_t timestamp;float x;float y;"
                             b"float z;float yaw;")
    out += ulog_message("A", struct.pack("<BH", 0, 0) + b"vehicle_local_position")
    out += ulog_message("A", struct.pack("<BH", 0, 1) + b"vehicle_local_position_setpoint")
    for k in range(20):
        t = 1000 + 10000 * k
        x = 0.1 * k
        out += ulog_message("D", struct.pack("<HQ7f3f2B", 0, t, x, 0.0, -1.0, 1.0, 0.0, 0.0,
                                             0.05 * k, 0.0, 0.0, 0.0, 0, 0))
        out += ulog_message("D", struct.pack("<HQ4f", 1, t, 2.0, 0.0, -1.0, 0.0))
        if k == 10:
            out += ulog_message("L", bytes([ord("6")]) + struct.pack("<Q", t) + b"takeoff")
            out += ulog_message("O", struct.pack("<H", 5))
    put("ulog", "flight.ulg", out)
    put("ulog", "truncated.ulg", out[:-7])


def delimited_logs():
    # First byte picks the preset (0 wayguide, 1 acsl, 2 nanobench), as in fuzz_delimited_log.cpp.
    rows = ["t[s],r_x[m],r_y[m],r_z[m],v_x[m/s],v_y[m/s],v_z[m/s],alpha3[rad],cmd_x[m],cmd_y[m],"
            "cmd_z[m],cmd_psi[rad]"]
    for k in range(30):
        t = 0.05 * k
        rows.append(f"{t:.2f},{0.1*k:.3f},0,1,2,0,0,{0.01*k:.3f},2,0,1,0.5")
    put("delimited_log", "wayguide.csv", b"\x00" + "\n".join(rows).encode() + b"\n")
    names = (["Current time [s]"] + [f"Position {a} [m]" for a in "xyz"] +
             [f"Velocity {a} [m/s]" for a in "xyz"] + ["Yaw [rad]", "Yaw_dot [rad/s]"] +
             [f"User-defined position {a} [m]" for a in "xyz"] +
             [f"User-defined velocity {a} [m/s]" for a in "xyz"] +
             [f"User-defined acceleration {a} [m/s^2]" for a in "xyz"] +
             ["User-defined yaw [rad]", "User-defined yaw_dot [rad/s]",
              "User-defined yaw_dot_dot [rad/s^2]"])
    lines = [",".join(names)]
    for k in range(30):
        vals = [0.02 * k, 0.1 * k, 0, -1, 2, 0, 0, 0.01 * k, 0.1, 1, 0, -1] + [0] * 9
        lines.append("[INFO][2024][x][y][z] " + ",".join(f"{v:g}" for v in vals))
    put("delimited_log", "acsl.csv", b"\x01" + "\n".join(lines).encode() + b"\n")
    rows = ["t,px,py,pz,vx,vy,vz,yaw,sp_ctrltarget_x,sp_ctrltarget_y,sp_ctrltarget_z,"
            "sp_ctrltarget_yaw"]
    for k in range(30):
        rows.append(f"{0.01*k:.2f},{0.01*k:.3f},0,0.5,1,0,0,{k},0.3,0,0.5,10")
    rows.append("0.30,nan,0,0.5,1,0,0,30,0.3,0,0.5,10")
    put("delimited_log", "nanobench.csv", b"\x02" + "\n".join(rows).encode() + b"\n")


def column_mappings():
    put("column_mapping", "preset.yaml", "preset: nanobench\nlength_scale: 0.001\n")
    put("column_mapping", "full.yaml",
        "time: time_us\ntime_scale: 1e-6\nposition: [x, y, z]\nvelocity: [vx, vy, vz]\n"
        "heading: yaw\nsetpoint: [sx, sy, sz]\nsetpoint_heading: syaw\nangles_in_degrees: true\n"
        "z_down: true\nheading_clockwise: true\ndelimiter: ';'\nbracket_prefix_fields: 2\n"
        "ignore_units_in_names: true\n")


def missions():
    # First byte picks the reader (even: .plan JSON, odd: QGC WPL), as in fuzz_mission.cpp.
    items = []
    for k, (lat, lon, cmd, frame) in enumerate([(47.3978, 8.5456, 16, 3), (47.3980, 8.5460, 82, 3),
                                                (47.3982, 8.5455, 16, 0), (47.3979, 8.5450, 178, 2)]):
        items.append({"type": "SimpleItem", "command": cmd, "frame": frame, "doJumpId": k + 1,
                      "autoContinue": True,
                      "params": [0, 0, 0, None if k == 1 else 90 * k, lat, lon, 10 + k]})
    items.append({"type": "ComplexItem", "complexItemType": "survey"})
    plan = {"fileType": "Plan", "version": 1, "groundStation": "QGroundControl",
            "mission": {"version": 2, "firmwareType": 12, "vehicleType": 2, "cruiseSpeed": 15,
                        "hoverSpeed": 5, "plannedHomePosition": [47.3977, 8.5455, 488.0],
                        "items": items},
            "geoFence": {"circles": [], "polygons": [], "version": 2},
            "rallyPoints": {"points": [], "version": 2}}
    put("mission", "mission.plan", b"\x00" + json.dumps(plan, indent=4).encode())
    wpl = ["QGC WPL 110",
           "0\t1\t0\t16\t0\t0\t0\t0\t47.3977\t8.5455\t488.0\t1",
           "1\t0\t3\t16\t0\t0\t0\t90\t47.3978\t8.5456\t10\t1",
           "2\t0\t3\t82\t0\t0\t0\tnan\t47.3980\t8.5460\t12\t1",
           "3\t0\t10\t16\t0\t0\t0\t0\t47.3982\t8.5455\t8\t1",
           "4\t0\t3\t21\t0\t0\t0\t0\t47.3979\t8.5450\t0\t1"]
    put("mission", "mission.waypoints", b"\x01" + "\n".join(wpl).encode() + b"\n")


if __name__ == "__main__":
    shutil.rmtree(CORPUS, ignore_errors=True)
    scenarios()
    campaigns()
    model_files()
    ulog()
    delimited_logs()
    column_mappings()
    missions()
    for d in sorted(CORPUS.iterdir()):
        print(d.name, len(list(d.iterdir())))
