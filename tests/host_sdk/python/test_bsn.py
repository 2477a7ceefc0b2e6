"""The Python module `bsn` and the bsn CLI over recordings: numpy arrays per
node, statistics equal to the C++ ones, errors, the example script."""
import json
import os
import socket
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

import bsn

CLI = os.environ.get("BSN_CLI")
EXAMPLE = os.path.join(os.path.dirname(__file__), "..", "..", "..", "host_sdk", "python", "examples",
                       "plot_recording.py")


@pytest.fixture
def recording(tmp_path):
    path = str(tmp_path / "run.bsnrec")
    truth = bsn.write_synthetic(path, nodes=3, seconds=20, rate_hz=50, loss=0.1, duplicates=0.05, reorder=0.03,
                                seed=21)
    return path, truth


# The environment for the bsn executable: without LD_PRELOAD, which the
# sanitizer run sets for this interpreter only (a statically sanitized
# executable refuses a second, shared ASan runtime).
CLI_ENV = {k: v for k, v in os.environ.items() if k != "LD_PRELOAD"}


def run_cli(*args):
    if not CLI:
        pytest.skip("BSN_CLI not set")
    return subprocess.run([CLI, *args], capture_output=True, text=True, timeout=60, env=CLI_ENV)


def test_load_gives_numpy_arrays_per_node(recording):
    path, truth = recording
    data = bsn.load(path)
    assert list(data["nodes"]) == ["pelvis", "thigh_r", "shank_r"]
    for t in truth:
        node = data["nodes"][t["label"]]
        n = len(node["time"])
        assert node["quaternion"].shape == (n, 4)
        assert node["euler_deg"].shape == (n, 3)
        assert node["dcm"].shape == (n, 3, 3)
        assert node["lost"].dtype == np.bool_
        received = ~node["lost"]
        assert received.sum() == t["samples_received"]
        assert np.isnan(node["quaternion"][node["lost"]]).all()
        norms = np.linalg.norm(node["quaternion"][received], axis=1)
        assert np.allclose(norms, 1.0, atol=1e-6)
        assert (np.abs(node["euler_deg"][received][:, 1]) <= 90.0).all()  # pitch range, seed eq. 3.32


def test_stats_match_truth_and_the_cpp_cli(recording):
    path, truth = recording
    stats = bsn.stats(path)
    for t, node in zip(truth, stats["nodes"]):
        assert node["label"] == t["label"]
        assert node["samples_received"] == t["samples_received"]
        assert node["samples_lost"] == t["samples_lost"]
        assert node["duplicates"] == t["duplicates"]
        assert node["loss_pct"] == pytest.approx(100.0 * t["samples_lost"] / (t["samples_lost"] + t["samples_received"]), rel=1e-5)
    assert bsn.load(path)["stats"]["nodes"] == stats["nodes"]
    result = run_cli("replay", path, "--json")
    assert result.returncode == 0, result.stderr
    cli = json.loads(result.stdout)
    for key in ("records", "bytes", "wall_seconds", "nodes"):
        assert key in cli
    assert cli["nodes"] == stats["nodes"]
    assert cli["records"] == stats["records"]


def test_stream_iterates_the_same_samples_as_load(recording):
    path, _ = recording
    counts = {}
    with bsn.open("file:" + path + "?pace=fast") as stream:
        for event in stream:
            if event["type"] == "orientation" and not event["lost"]:
                counts[event["short_addr"]] = counts.get(event["short_addr"], 0) + 1
    data = bsn.load(path)
    for node in data["nodes"].values():
        assert counts[node["short_addr"]] == int((~node["lost"]).sum())


def test_bad_input_raises_clear_errors(tmp_path):
    empty = tmp_path / "empty.bsnrec"
    empty.write_bytes(b"")
    with pytest.raises(bsn.RecordingError, match="empty"):
        bsn.load(str(empty))
    with pytest.raises(ValueError, match="unknown scheme"):
        bsn.open("carrier-pigeon:coop")
    with pytest.raises(bsn.TransportError, match="refused"):
        with socket.socket() as s:
            s.bind(("127.0.0.1", 0))
            port = s.getsockname()[1]
        bsn.open(f"tcp://127.0.0.1:{port}")


def test_example_script_writes_png(tmp_path):
    out = tmp_path / "plot.png"
    env = dict(os.environ)
    result = subprocess.run([sys.executable, EXAMPLE, str(tmp_path / "ex.bsnrec"), "--synthetic", "--out", str(out)],
                            capture_output=True, text=True, env=env, timeout=120)
    assert result.returncode == 0, result.stderr
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


# --- the bsn CLI -----------------------------------------------------------

def test_cli_help_everywhere():
    for sub in (["monitor"], ["record"], ["replay"], ["export"], ["node"], ["node", "rate"], ["node", "label"]):
        result = run_cli(*sub, "--help")
        assert result.returncode == 0, (sub, result.stderr)
        assert "Usage" in result.stdout or "usage" in result.stdout.lower()


@pytest.mark.parametrize("args, expected", [
    (["monitor", "bogus://x", "--duration", "1"], "unknown scheme"),
    (["record", "serial:///dev/ttyBSN_MISSING?baud=115200", "--out", "/tmp/x.bsnrec"], "/dev/ttyBSN_MISSING"),
    (["export", "/nonexistent.bsnrec", "--format", "sto", "--out", "/tmp/x.sto"], "cannot open"),
    (["export", "x.bsnrec", "--format", "xls", "--out", "/tmp/x"], "xls"),
    (["replay"], "file"),
    (["node", "rate", "500", "--uri", "tcp://127.0.0.1:1"], "500"),
    (["node", "start", "--uri", "tcp://127.0.0.1:9", "--node", "kitchen"], "--node"),
])
def test_cli_wrong_arguments_say_what_was_expected(args, expected):
    result = run_cli(*args)
    assert result.returncode != 0
    assert expected in (result.stderr + result.stdout)


def test_cli_refused_tcp_and_empty_and_corrupt_files(tmp_path):
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    result = run_cli("monitor", f"tcp://127.0.0.1:{port}", "--duration", "1")
    assert result.returncode != 0 and "refused" in result.stderr
    empty = tmp_path / "empty.bsnrec"
    empty.write_bytes(b"")
    result = run_cli("replay", str(empty))
    assert result.returncode != 0 and "empty" in result.stderr
    good = tmp_path / "good.bsnrec"
    bsn.write_synthetic(str(good), nodes=1, seconds=2)
    data = bytearray(good.read_bytes())
    data[40] ^= 0xFF
    corrupt = tmp_path / "corrupt.bsnrec"
    corrupt.write_bytes(bytes(data))
    result = run_cli("replay", str(corrupt))
    assert result.returncode != 0 and "corrupt" in result.stderr
    result = run_cli("node", "start", "--uri", "file:" + str(good))
    assert result.returncode != 0 and "recording cannot take commands" in result.stderr


def test_cli_export_sto_and_csv(recording, tmp_path):
    path, truth = recording
    sto = tmp_path / "run.sto"
    result = run_cli("export", path, "--format", "sto", "--out", str(sto))
    assert result.returncode == 0, result.stderr
    lines = sto.read_text().splitlines()
    assert lines[1] == "DataType=Quaternion"
    assert lines[lines.index("endheader") + 1].split("\t") == ["time", "pelvis_imu", "thigh_r_imu", "shank_r_imu"]
    csv = tmp_path / "run.csv"
    result = run_cli("export", path, "--format", "csv", "--out", str(csv))
    assert result.returncode == 0, result.stderr
    rows = csv.read_text().splitlines()
    lost = sum(1 for r in rows[1:] if r.split(",")[7] == "1")
    assert lost >= sum(t["samples_lost"] for t in truth)


def test_cli_record_over_tcp_then_replay(recording, tmp_path):
    """A TCP server plays the coordinator; bsn record captures it; a kill -9
    during recording loses at most the last second."""
    path, _ = recording
    # The host-link bytes of the recording, as a coordinator would send them.
    payload = b"".join(chunk for chunk in _chunks(path))
    server = socket.socket()
    server.bind(("127.0.0.1", 0))
    server.listen(1)
    port = server.getsockname()[1]
    sent_at = []

    def serve():
        conn, _ = server.accept()
        with conn:
            step = 4096
            for i in range(0, len(payload), step):
                conn.sendall(payload[i:i + step])
                sent_at.append((time.monotonic(), i + len(payload[i:i + step])))
                time.sleep(0.02)
            time.sleep(30)

    thread = threading.Thread(target=serve, daemon=True)
    thread.start()
    out = tmp_path / "captured.bsnrec"
    if not CLI:
        pytest.skip("BSN_CLI not set")
    proc = subprocess.Popen([CLI, "record", f"tcp://127.0.0.1:{port}", "--out", str(out)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=CLI_ENV)
    time.sleep(2.5)
    proc.kill()  # SIGKILL: no chance to flush anything more
    killed_at = time.monotonic()
    proc.wait()
    server.close()
    captured = sum(len(c) for c in _chunks(str(out)))
    sent_a_second_before = max((n for t, n in sent_at if t <= killed_at - 1.0), default=0)
    assert captured >= sent_a_second_before
    assert payload.startswith(b"".join(_chunks(str(out))))


def _chunks(path):
    """Reads .bsnrec records (docs/host-sdk.md layout) in Python, independently of the C++ reader."""
    import struct
    with open(path, "rb") as f:
        data = f.read()
    assert data[:6] == b"BSNREC"
    offset = 8
    while offset + 10 <= len(data):
        _, length = struct.unpack_from("<QH", data, offset)
        if offset + 12 + length > len(data):
            break
        yield data[offset + 10:offset + 10 + length]
        offset += 12 + length


def test_sim_uri_streams_the_simulated_body():
    """sim: URIs are registered at import: the lower-body-7 network decoded
    from the simulator, as fast as it runs."""
    labels = set()
    samples = 0
    with bsn.open("sim:lower-body-7?realtime=0&seconds=3") as stream:
        for event in stream:
            if event["type"] == "orientation" and not event["lost"]:
                samples += 1
                labels.add(event["short_addr"])
    assert len(labels) == 7
    assert samples > 7 * 50  # 7 nodes at 100 Hz: at least 0.5 s each after joining
