#!/usr/bin/env python3
"""Writes the seed corpora under tests/fuzz/corpus/<reader>/: small valid files of every format
the readers accept, so that the fuzzers start from deep inside the parsers. The scenario and
campaign seeds are copies of experiments/; the rest is generated here. Re-run after a format
changes: python3 tests/fuzz/make_corpus.py"""
import json
import math
import pathlib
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


def ulog_header(timestamp=1000):
    return b"ULog\x01\x12\x35" + bytes([1]) + struct.pack("<Q", timestamp)


def ulog_flag_bits():
    return ulog_message("B", bytes(16) + struct.pack("<QQQ", 0, 0, 0))


def ulog_info(key, value):
    return ulog_message("I", bytes([len(key)]) + key + value)


def ulog_subscribe(msg_id, topic, multi_id=0):
    return ulog_message("A", struct.pack("<BH", multi_id, msg_id) + topic)


def ulog_data(msg_id, payload):
    return ulog_message("D", struct.pack("<H", msg_id) + payload)


def ulog_flight(stamp=lambda k: 1000 + 10000 * k, samples=20):
    """vehicle_local_position (with a nested vec3 and padding) and its setpoint: the shape
    flight_record_from_ulog reads; `stamp(k)` is sample k's time in us."""
    out = ulog_header() + ulog_flag_bits()
    out += ulog_info(b"char[5] sys_name", b"PX4v1")
    key = b"float MPC_XY_VEL_MAX"
    out += ulog_message("P", bytes([len(key)]) + key + struct.pack("<f", 12.0))
    out += ulog_message("F", b"vec3:float[3] v;")
    out += ulog_message("F", b"vehicle_local_position:uint64_t timestamp;float x;float y;float z;"
                             b"float vx;float vy;float vz;float heading;vec3 acc;uint8_t[2] _padding0;")
    out += ulog_message("F", b"vehicle_local_position_setpoint:uint64_t timestamp;float x;float y;"
                             b"float z;float yaw;")
    out += ulog_subscribe(0, b"vehicle_local_position")
    out += ulog_subscribe(1, b"vehicle_local_position_setpoint")
    for k in range(samples):
        t = stamp(k)
        x = 0.1 * k
        out += ulog_data(0, struct.pack("<Q7f3f2B", t, x, 0.0, -1.0, 1.0, 0.0, 0.0,
                                        0.05 * k, 0.0, 0.0, 0.0, 0, 0))
        out += ulog_data(1, struct.pack("<Q4f", t, 2.0, 0.0, -1.0, 0.0))
        if k == 10:
            out += ulog_message("L", bytes([ord("6")]) + struct.pack("<Q", t) + b"takeoff")
            out += ulog_message("O", struct.pack("<H", 5))
    return out


def ulog_triplet():
    """The setpoint as PX4's position_setpoint_triplet: a format nesting another three times,
    arrays of nested types, every basic type, multi-instance topics, and the other message kinds
    (multi info, default parameter, tagged log, sync, removed subscription)."""
    out = ulog_header() + ulog_flag_bits()
    out += ulog_info(b"char[3] ver_hw", b"SIM")
    out += ulog_info(b"uint32_t ver_sw_release", struct.pack("<I", 0x010E0000))
    key = b"char[4] perf_top"
    out += ulog_message("M", bytes([0, len(key)]) + key + b"abcd")
    key = b"int32_t COM_RC_IN_MODE"
    out += ulog_message("P", bytes([len(key)]) + key + struct.pack("<i", 1))
    key = b"float MPC_Z_VEL_MAX_UP"
    out += ulog_message("Q", bytes([1, len(key)]) + key + struct.pack("<f", 3.0))
    out += ulog_message("F", b"position_setpoint:uint64_t timestamp;double lat;double lon;float x;"
                             b"float y;float z;float yaw;bool valid;uint8_t type;int8_t[2] flags;"
                             b"uint8_t[4] _padding0;")
    out += ulog_message("F", b"position_setpoint_triplet:uint64_t timestamp;position_setpoint "
                             b"previous;position_setpoint current;position_setpoint next;")
    out += ulog_message("F", b"vehicle_local_position:uint64_t timestamp;float x;float y;float z;"
                             b"float vx;float vy;float vz;float heading;")
    out += ulog_message("F", b"sensor_combined:uint64_t timestamp;float[3] gyro_rad;"
                             b"int16_t[3] accel;uint16_t n;int32_t dt;uint32_t dt2;int64_t big;"
                             b"char[8] name;uint8_t[6] _padding0;")
    out += ulog_message("F", b"wind:uint64_t timestamp;sensor_combined[2] s;")
    out += ulog_subscribe(0, b"vehicle_local_position")
    out += ulog_subscribe(1, b"position_setpoint_triplet")
    out += ulog_subscribe(2, b"sensor_combined", 0)
    out += ulog_subscribe(3, b"sensor_combined", 1)
    out += ulog_subscribe(4, b"wind")
    setpoint = lambda t, x: struct.pack("<Qdd4f?Bbb4x", t, 47.39, 8.54, x, 0.5, -2.0, 0.3, True, 0, 1, -1)
    sensor = lambda t: struct.pack("<Q3f3hHiIq8s", t, 0.1, 0.2, 0.3, -1, 2, -3, 7, -5, 5, -1 << 40,
                                   b"imu0\0\0\0\0")
    for k in range(15):
        t = 5000 + 20000 * k
        out += ulog_data(0, struct.pack("<Q7f", t, 0.05 * k, 0.5, -2.0, 0.5, 0.0, 0.0, 0.3))
        out += ulog_data(1, struct.pack("<Q", t) + setpoint(t, 0.0) + setpoint(t, 1.0) +
                         setpoint(t, 2.0))
        out += ulog_data(2, sensor(t) + bytes(6))
        out += ulog_data(3, sensor(t))  # trailing padding not written
        out += ulog_data(4, struct.pack("<Q", t) + sensor(t) + bytes(6) + sensor(t) + bytes(6))
        if k == 3:
            out += ulog_message("C", bytes([ord("4")]) + struct.pack("<HQ", 7, t) + b"tagged")
            out += ulog_message("S", b"\x2F\x73\x13\x20\x25\x0C\xBB\x12")
        if k == 12:
            out += ulog_message("R", struct.pack("<H", 4))
    return out


def ulog_trajectory():
    """trajectory_setpoint with a float[3] position, the newer PX4 setpoint."""
    out = ulog_header() + ulog_flag_bits()
    out += ulog_message("F", b"vehicle_local_position:uint64_t timestamp;float x;float y;float z;"
                             b"float vx;float vy;float vz;float yaw;")
    out += ulog_message("F", b"trajectory_setpoint:uint64_t timestamp;float[3] position;"
                             b"float[3] velocity;float yaw;float yawspeed;")
    out += ulog_subscribe(0, b"vehicle_local_position")
    out += ulog_subscribe(1, b"trajectory_setpoint")
    for k in range(12):
        t = 100 + 10000 * k
        out += ulog_data(0, struct.pack("<Q7f", t, 0.02 * k, 0.0, -1.0, 0.2, 0.0, 0.0, 0.1))
        y = float("nan") if k == 5 else 0.5  # PX4 marks an unused axis NaN
        out += ulog_data(1, struct.pack("<Q8f", t, 1.0, y, -1.0, 0, 0, 0, 0.1, 0))
    return out


def ulog_limits():
    """Sizes at the edges: an array of 65535, a format of exactly 65535 bytes, nesting 30 deep."""
    out = ulog_header()
    out += ulog_message("F", b"big:uint8_t[65527] _padding0;uint64_t timestamp;")
    chain = b"n0:uint64_t timestamp;float x;"
    out += ulog_message("F", chain)
    for d in range(1, 30):
        out += ulog_message("F", b"n%d:uint64_t timestamp;n%d inner;" % (d, d - 1))
    out += ulog_subscribe(0, b"big")
    out += ulog_subscribe(1, b"n29")
    out += ulog_data(1, struct.pack("<Q", 1) * 30 + struct.pack("<f", 2.0))
    return out


def ulog_tiny(formats, topic, payload):
    """The smallest whole ULog: formats, one subscription, one data message. Short seeds let the
    fuzzer's mutations land on the array lengths and type names often."""
    out = ulog_header(0)
    for f in formats:
        out += ulog_message("F", f)
    return out + ulog_subscribe(0, topic) + ulog_data(0, payload)


def ulog():
    put("ulog", "tiny-array.ulg", ulog_tiny([b"T:uint64_t timestamp;float[2] x;"], b"T",
                                            struct.pack("<Q2f", 1, 0.5, 1.5)))
    put("ulog", "tiny-nested.ulg",
        ulog_tiny([b"P:uint8_t[2] _padding0;float v;", b"T:uint64_t timestamp;P[2] p;float x;"],
                  b"T", struct.pack("<Q2xf2xff", 1, 0.5, 1.5, 2.5)))
    flight = ulog_flight()
    put("ulog", "flight.ulg", flight)
    put("ulog", "truncated.ulg", flight[:-7])
    put("ulog", "triplet.ulg", ulog_triplet())
    put("ulog", "trajectory.ulg", ulog_trajectory())
    put("ulog", "limits.ulg", ulog_limits())
    # Timestamps: a lone jump ahead, a step back, a gap of an hour.
    put("ulog", "time-jump.ulg", ulog_flight(lambda k: 10**12 if k == 9 else 1000 + 10000 * k))
    put("ulog", "time-back.ulg", ulog_flight(lambda k: 1000 + 10000 * (5 if k == 9 else k)))
    put("ulog", "time-gap.ulg", ulog_flight(lambda k: 1000 + 10000 * k + (3600 * 10**6 if k > 9 else 0)))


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


# Dictionaries (libFuzzer -dict=tests/fuzz/<reader>.dict): the tokens of each format, the names
# the readers look for (taken from their sources), and the boundary values of the bounds they check.
NUMBERS = ["0", "-0", "1", "-1", "1e300", "-1e300", "1e-300", "1e308", "4.9e-324", "nan", ".nan",
           ".inf", "-.inf", "inf", "65535", "65536", "2147483647", "2147483648", "4294967296",
           "9223372036854775807", "18446744073709551616", "99999999999999999999", "1e9", "1e12"]


def dict_entry(token):
    body = "".join(c if 32 <= ord(c) < 127 and c not in '"\\' else "\\x%02x" % ord(c)
                   for c in token)
    return '"' + body + '"'


def write_dict(reader, tokens, raw=()):
    lines = ["# libFuzzer dictionary for fuzz_%s, written by tests/fuzz/make_corpus.py" % reader]
    lines += sorted({dict_entry(t) for t in tokens})
    lines += list(raw)
    (HERE / (reader + ".dict")).write_text("\n".join(lines) + "\n")


def source_names(*paths):
    """The quoted lower-case names in the given sources: the keys a reader accepts."""
    import re
    names = set()
    for p in paths:
        names |= set(re.findall(r'"([A-Za-z_][A-Za-z0-9_.]*)"', (ROOT / p).read_text()))
    return names


def ulog_dict_raw():
    """Binary entries: the magic, message headers, lengths and timestamps at the limits."""
    def hexed(b):
        return '"' + "".join("\\x%02x" % c for c in b) + '"'
    raw = [hexed(b"ULog\x01\x12\x35"), hexed(b"\x00\x00\x00\x00\x00\x00\x00\x00")]
    for size in (0, 1, 2, 3, 8, 255, 256, 65534, 65535):
        for kind in "FAD":
            raw.append(hexed(struct.pack("<HB", size, ord(kind))))
    for t in (0, 1, 10**6, 10**12, 2**53, 2**63, 2**64 - 1):
        raw.append(hexed(struct.pack("<Q", t)))
    raw.append(hexed(struct.pack("<f", float("nan"))))
    raw.append(hexed(struct.pack("<d", float("inf"))))
    return raw


def dictionaries():
    yaml = [": ", "- ", "[", "]", "{", "}", ",", "? ", "&a ", "*a", "!!float ", "|", ">", "---",
            "\n  ", "#", "'", '"', "~", "null"] + NUMBERS
    scenario_keys = source_names("src/scenario/scenario.cpp", "src/scenario/disturbance_config.cpp",
                                 "src/scenario/guidance_registry.cpp", "src/config/yaml_util.cpp")
    write_dict("scenario", yaml + [k + ":" for k in scenario_keys] + list(scenario_keys))
    campaign_keys = source_names("src/app/campaign.cpp") | scenario_keys
    write_dict("campaign", yaml + [k + ":" for k in campaign_keys])
    model_keys = source_names("src/scenario/model_file.cpp")
    write_dict("model_file", yaml + [k + ":" for k in model_keys] + ["x", "y", "z", "heading"])
    mapping_keys = source_names("estimators/src/log_readers.cpp")
    write_dict("column_mapping", yaml + [k + ":" for k in mapping_keys])
    csv = [",", ";", "\t", "\n", "\r\n", '"', "[", "]", " [m]", " [rad]", " [deg]", "t[s]"] + NUMBERS
    write_dict("delimited_log", csv + list(mapping_keys))
    json_tokens = ["{", "}", "[", "]", ":", ",", '"', "true", "false", "null", "\\u0000",
                   "\\ud800", "QGC WPL 110", "\t"] + NUMBERS
    mission_names = source_names("src/scenario/mission_file.cpp")
    write_dict("mission", json_tokens + ['"%s"' % k for k in mission_names])
    ulog_tokens = ["int8_t", "uint8_t", "int16_t", "uint16_t", "int32_t", "uint32_t", "int64_t",
                   "uint64_t", "float", "double", "bool", "char", "[", "]", ";", ":", " ",
                   "_padding0", "timestamp", "[0]", "[1]", "[3]", "[65535]", "[65536]",
                   "[2147483647]", "[4294967296]", "[-1]", "vehicle_local_position",
                   "vehicle_local_position_setpoint", "trajectory_setpoint",
                   "position_setpoint_triplet", "position_setpoint", "current", "position", "x",
                   "y", "z", "vx", "vy", "vz", "heading", "yaw", "char[5] sys_name", "float "]
    write_dict("ulog", ulog_tokens, ulog_dict_raw())


if __name__ == "__main__":
    # Regression inputs (regression-*) are added by hand; everything else is regenerated.
    for f in CORPUS.glob("*/*"):
        if not f.name.startswith("regression-"):
            f.unlink()
    scenarios()
    campaigns()
    model_files()
    ulog()
    delimited_logs()
    column_mappings()
    missions()
    dictionaries()
    for d in sorted(CORPUS.iterdir()):
        print(d.name, len(list(d.iterdir())))
