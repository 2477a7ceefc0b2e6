#!/usr/bin/python3
"""bsn sim --realtime --serve through the command line, as a user runs it:
the served host link is recorded by `bsn record tcp://...` until the run
ends (clean end of stream), the recording decodes to every lower-body-7
node, `bsn node identify` over the same TCP link is acknowledged, a
`sim:` URI works for `bsn record`, and wrong serve arguments exit 2 naming
what was expected."""
import json
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from cli_check import CliCheck  # noqa: E402

BSN = sys.argv[1]
cli = CliCheck(BSN)
run, check = cli.run, cli.check


with tempfile.TemporaryDirectory() as tmp:
    # 6 virtual seconds at 5x real time: 1.2 s of wall time.
    server = subprocess.Popen([BSN, "sim", "lower-body-7", "--realtime", "--speed", "5", "--seconds", "6",
                               "--serve", "tcp://127.0.0.1:0", "--json"],
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    first = server.stdout.readline().strip()
    check(first.startswith("serving tcp://127.0.0.1:"), "first line says where it serves: %r" % first)
    uri = first.split()[-1] if first else "tcp://127.0.0.1:1"
    recording = os.path.join(tmp, "served.bsnrec")
    recorder = subprocess.Popen([BSN, "record", uri, "--out", recording],
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    identify = run("node", "identify", "--uri", uri, "--node", "all", "--timeout", "3", "1")
    check(identify.returncode == 0, "identify over TCP acknowledged: %s %s" % (identify.stdout, identify.stderr))
    recorded = recorder.wait(timeout=20)
    check(recorded == 0, "bsn record ends cleanly with the run: %s" % recorder.stderr.read())
    out, err = server.communicate(timeout=20)
    check(server.returncode == 0, "bsn sim --serve exits 0: %s" % err)
    summary = json.loads(out.strip().splitlines()[-1]) if out.strip() else {}
    check(len(summary.get("nodes", [])) == 7, "summary has 7 nodes")
    replay = run("replay", recording, "--json")
    check(replay.returncode == 0, "replay of the served recording: %s" % replay.stderr)
    if replay.returncode == 0:
        nodes = json.loads(replay.stdout)["nodes"]
        streaming = [n for n in nodes if n["samples_received"] > 100]
        check(len(streaming) == 7, "all 7 nodes decoded from the TCP stream: %s" %
              [(n["label"], n["samples_received"]) for n in nodes])

    # sim: URI straight into bsn record (as fast as possible).
    fast = os.path.join(tmp, "sim.bsnrec")
    record = run("record", "sim:lower-body-7?realtime=0&seconds=3", "--out", fast)
    check(record.returncode == 0, "bsn record sim:... : %s" % record.stderr)
    replay = run("replay", fast, "--json")
    if replay.returncode == 0:
        check(len(json.loads(replay.stdout)["nodes"]) == 7, "sim: recording has 7 nodes")
    else:
        check(False, "replay of the sim: recording: %s" % replay.stderr)

    bad = run("sim", "lower-body-7", "--serve", "udp://127.0.0.1:5", "--seconds", "1")
    check(bad.returncode == 2 and "tcp://HOST:PORT" in bad.stderr, "bad --serve URI: %r" % bad.stderr)
    star = run("sim", "star", "--realtime", "--seconds", "1")
    check(star.returncode == 2 and "body scenario" in star.stderr, "--realtime on star: %r" % star.stderr)

cli.finish()
