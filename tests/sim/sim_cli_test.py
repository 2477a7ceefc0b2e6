"""bsn sim / bsn rangetest from the outside: exit codes, messages, JSON."""
import json
import os
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from cli_check import CliCheck  # noqa: E402

BSN = sys.argv[1]
# Later checks read the output of earlier ones: stop at the first failure.
cli = CliCheck(BSN, stop_at_first_failure=True, timeout=120)
run, check = cli.run, cli.check


listing = run("sim", "--list")
check(listing.returncode == 0 and "star" in listing.stdout and "range" in listing.stdout, listing.stdout)

bad = run("sim", "star", "--set", "nodes=0")
check(bad.returncode == 2, f"exit {bad.returncode}")
check("--set nodes=0" in bad.stderr and "'nodes'" in bad.stderr and "[1, 254]" in bad.stderr, bad.stderr)

with tempfile.TemporaryDirectory() as tmp:
    path = os.path.join(tmp, "s.toml")
    with open(path, "w") as f:
        f.write('nodes = 2\n[coordinator]\nchanel = 12\n')
    bad = run("sim", path)
    check(bad.returncode == 2 and f"{path}:3" in bad.stderr and "coordinator.chanel" in bad.stderr, bad.stderr)

    good = run("sim", "star", "--seconds", "2", "--set", "nodes=3", "--json", "--trace-hash", "--pcap", os.path.join(tmp, "a.pcap"))
    check(good.returncode == 0, good.stderr)
    summary = json.loads(good.stdout)
    check(len(summary["nodes"]) == 3, summary)
    check(summary["network"]["frames_sent"] == 60, summary["network"])
    check(summary["network"]["delivery_ratio"] >= 0.99, summary["network"])
    check(summary["network"]["sim_seconds"] == 2, summary["network"])
    check(os.path.getsize(os.path.join(tmp, "a.pcap")) > 24 + 60 * 16, "pcap too small")
    # The air as tshark's 802.15.4 dissector reads it: per node, its data
    # frames (type 1, ACK request, to the coordinator 0x0000 in the PAN,
    # 20 + 11 octets + 10 of ENC-MIC-32: security enabled, level 5, key id
    # mode 1) and an ACK (type 2, 5 octets) for (nearly) every one.
    if shutil.which("tshark"):
        fields = subprocess.run(
            ["tshark", "-r", os.path.join(tmp, "a.pcap"), "-T", "fields", "-e", "wpan.frame_type", "-e",
             "wpan.ack_request", "-e", "wpan.dst16", "-e", "wpan.src16", "-e", "frame.len", "-e", "wpan.security", "-e", "wpan.aux_sec.sec_level", "-e",
             "wpan.aux_sec.key_id_mode"],
            capture_output=True, text=True, timeout=60).stdout.split("\n")
        rows = [line.split("\t") for line in fields if line]
        data = [r for r in rows if int(r[0], 16) == 1]
        acks = [r for r in rows if int(r[0], 16) == 2]
        check(len(data) >= 60 and all(r[1] == "1" and r[2] == "0x0000" and r[4] == "41" for r in data), rows[:5])
        check(all(r[5] in ("1", "True") and r[6] == "0x05" and r[7] == "0x01" for r in data), rows[:5])
        check(sorted({r[3] for r in data}) == ["0x0001", "0x0002", "0x0003"], rows[:5])
        check(0.95 * len(data) <= len(acks) <= len(data) and all(r[4] == "5" for r in acks), (len(acks), len(data)))
    again = json.loads(run("sim", "star", "--seconds", "2", "--set", "nodes=3", "--json", "--trace-hash").stdout)
    check(again["network"]["trace_hash"] == summary["network"]["trace_hash"], "same seed, different trace")
    check(len(summary["network"]["trace_hash"]) >= 8, summary["network"])
    # Without --trace-hash the run is the same; the hash is just not computed.
    plain = json.loads(run("sim", "star", "--seconds", "2", "--set", "nodes=3", "--json").stdout)
    check(plain["network"]["trace_hash"] is None, plain["network"])
    check(plain["nodes"] == summary["nodes"], "the trace hash changed the run")

points = json.loads(run("rangetest", "--json", "--frames", "200", "--distance", "10:100:45").stdout)
check([p["distance_m"] for p in points] == [10, 55, 100], points)
keys = {"distance_m", "tx_power_dbm", "payload_bytes", "psdu_bytes", "security", "security_rejected", "mic_failures",
        "counter_rejected", "frames", "rssi_dbm", "snr_db", "lqi", "per_first_attempt",
        "delivery_after_retries", "mean_retries", "analytical_per"}
check(all(set(p) == keys for p in points), points[0].keys())
check(points[0]["delivery_after_retries"] == 1.0 and points[2]["delivery_after_retries"] == 0.0, points)

check(all(p["security"] == "enc-mic-32" and p["psdu_bytes"] == 41 for p in points), points[0])
bad = run("rangetest", "--payload", "107")
check(bad.returncode == 2 and "4..106" in bad.stderr and "enc-mic-32" in bad.stderr, bad.stderr)
clear = json.loads(run("rangetest", "--json", "--frames", "20", "--distance", "10", "--security", "none",
                       "--payload", "116").stdout)
check(clear[0]["security"] == "none" and clear[0]["psdu_bytes"] == 127 and clear[0]["delivery_after_retries"] == 1.0,
      clear)
bad = run("sim", "star", "--set", "payload=110")
check(bad.returncode == 2 and "--set payload=110" in bad.stderr and "at most 106" in bad.stderr, bad.stderr)
# Body scenarios: a crystal out of range names the override; a short run
# with a drifting node reports its clock and the formation channel.
bad = run("sim", "lower-body-7", "--set", "nodes.2.crystal_ppm=400")
check(bad.returncode == 2 and "--set nodes.2.crystal_ppm=400" in bad.stderr and "[-200, 200]" in bad.stderr,
      bad.stderr)
body = json.loads(run("sim", "lower-body-7", "--seconds", "2", "--set", "nodes.2.crystal_ppm=40", "--json").stdout)
check(body["network"]["formed"] is True and body["network"]["channel"] == 15, body["network"])
check(body["nodes"][1]["crystal_ppm"] == 40 and 0 < body["nodes"][1]["clock_error_ms"] <= 0.08, body["nodes"][1])
check(body["nodes"][0]["crystal_ppm"] == 0 and body["nodes"][0]["clock_error_ms"] == 0, body["nodes"][0])
bad = run("rangetest", "--distance", "9:3:1")
check(bad.returncode == 2 and "A:B:STEP" in bad.stderr, bad.stderr)
print("ok")
