#!/usr/bin/python3
"""bsn node commission / remove through the command line, as a user runs
them against `bsn sim lower-body-7 --realtime --serve`: a new node's
install code is acknowledged, removing a streaming node is acknowledged
and that node stops sending (told to leave), removing an unknown node is
refused by the coordinator (exit 1, "unknown node"); wrong arguments exit
2 naming what was expected, before anything is sent."""
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from cli_check import CliCheck  # noqa: E402

BSN = sys.argv[1]
cli = CliCheck(BSN)
run, check = cli.run, cli.check

# The published ZigBee example install code (CRC b5c3 least significant first).
GOOD_CODE = "83FED3407A939723A5C639B26916D505C3B5"
FIRST_NODE = "00:12:4b:00:00:a0:00:01"  # lower-body-7's first node (sim kNodeIeeeBase + 1)


# Wrong arguments: refused before connecting (the port is never listened on).
NOWHERE = "tcp://127.0.0.1:1"
for args, expected in [
    (["commission", "00:12:4b:zz:00:00:00:01", GOOD_CODE], "EUI-64"),
    (["commission", "00:12:4b:00:00:00:01", GOOD_CODE], "EUI-64"),
    (["commission", FIRST_NODE, "83FED3407A"], "8, 10, 14 or 18"),
    (["commission", FIRST_NODE, "83FED3407A939723A5C639B26916D505C3B4"], "CRC"),
    (["commission", FIRST_NODE, "83FED3407A939723A5C639B26916D505C3BX"], "hex"),
    (["remove", "not-an-address"], "EUI-64"),
]:
    result = run("node", *args, "--uri", NOWHERE)
    check(result.returncode == 2 and expected in result.stderr,
          "node %s: exit 2 naming %r: %d %r" % (" ".join(args), expected, result.returncode, result.stderr))
missing = run("node", "commission", FIRST_NODE, "--uri", NOWHERE)
check(missing.returncode != 0 and "code" in missing.stderr.lower(), "commission without CODE: %r" % missing.stderr)

# 6 virtual seconds at 4x real time.
server = subprocess.Popen([BSN, "sim", "lower-body-7", "--realtime", "--speed", "4", "--seconds", "6",
                           "--serve", "tcp://127.0.0.1:0", "--json"],
                          stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
first = server.stdout.readline().strip()
check(first.startswith("serving tcp://127.0.0.1:"), "first line says where it serves: %r" % first)
uri = first.split()[-1] if first else NOWHERE
commission = run("node", "commission", "00:12:4b:00:00:00:99:01", GOOD_CODE, "--uri", uri, "--timeout", "3")
check(commission.returncode == 0 and ": ok" in commission.stdout,
      "commission acknowledged: %d %r %r" % (commission.returncode, commission.stdout, commission.stderr))
remove = run("node", "remove", FIRST_NODE, "--uri", uri, "--timeout", "3")
check(remove.returncode == 0 and ": ok" in remove.stdout,
      "remove acknowledged: %d %r %r" % (remove.returncode, remove.stdout, remove.stderr))
unknown = run("node", "remove", "00:12:4b:00:ff:ff:ff:ff", "--uri", uri, "--timeout", "3")
check(unknown.returncode == 1 and "unknown node" in unknown.stderr,
      "remove of an unknown node refused: %d %r %r" % (unknown.returncode, unknown.stdout, unknown.stderr))
out, err = server.communicate(timeout=30)
check(server.returncode == 0, "bsn sim --serve exits 0: %s" % err)
summary = json.loads(out.strip().splitlines()[-1]) if out.strip() else {}
nodes = summary.get("nodes", [])
check(len(nodes) == 7, "summary has 7 nodes")
if len(nodes) == 7:
    sent = [n.get("sent", 0) for n in nodes]
    # The removed node stopped when it was told to leave (well before the
    # end); the others streamed to the end.
    check(sent[0] < 0.8 * min(sent[1:]), "the removed node stopped sending: %s" % sent)
    print("frames sent per node:", sent)

cli.finish()
