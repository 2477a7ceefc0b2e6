#!/usr/bin/python3
"""OrientationDeltaBatch written by nanopb, read by the standard protobuf
library: every batch parses, and the quaternions rebuilt here from the
layout documented in bsn_profile.proto (an implementation independent of
app_profile's) match the encoder's inputs within the stated 0.05 degrees;
consecutive batches cover consecutive sample indices.

usage: delta_interop_test.py --tool TOOL --python-dir DIR
"""
import argparse
import math
import subprocess
import sys


def rebuild(batch):
    """Quaternions (w, x, y, z) of one batch, from the documented layout."""
    values = list(batch.values)
    assert len(values) % 3 == 0, "3 integers per sample"
    out = []
    prev = [None, None]
    for k in range(len(values) // 3):
        r = values[3 * k:3 * k + 3]
        if k == 0:
            v = r
        elif k == 1:
            v = [r[j] + prev[0][j] for j in range(3)]
        else:
            v = [r[j] + 2 * prev[0][j] - prev[1][j] for j in range(3)]
        assert all(-8191 <= x <= 8191 for x in v + r), (v, r)
        prev = [v, prev[0]]
        c = [x / 8191.0 for x in v]
        dropped = math.sqrt(max(0.0, 1.0 - sum(x * x for x in c)))
        q = c[:batch.dropped_component] + [dropped] + c[batch.dropped_component:]
        out.append(q)
    return out


def angle_deg(a, b):
    na = math.sqrt(sum(x * x for x in a))
    nb = math.sqrt(sum(x * x for x in b))
    dot = abs(sum(x * y for x, y in zip(a, b))) / (na * nb)
    return 2.0 * math.degrees(math.acos(min(1.0, dot)))


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--tool", required=True)
    parser.add_argument("--python-dir", required=True)
    args = parser.parse_args()
    sys.path.insert(0, args.python_dir)
    import bsn_profile_pb2 as pb  # noqa: E402

    lines = subprocess.run([args.tool], check=True, capture_output=True, text=True).stdout.split("\n")
    batches = 0
    samples = 0
    worst = 0.0
    next_index = 0
    octets = 0
    for line in filter(None, lines):
        fields = line.split()
        data = bytes.fromhex(fields[0])
        inputs = [list(map(float, fields[1 + 4 * i:5 + 4 * i])) for i in range((len(fields) - 1) // 4)]
        batch = pb.OrientationDeltaBatch()
        batch.ParseFromString(data)
        assert batch.SerializeToString() == data, "canonical encoding: python writes the same bytes"
        assert batch.first_sample_index == next_index, (batch.first_sample_index, next_index)
        assert batch.sample_period_us == 10000 and batch.flags == pb.ORIENTATION_FLAG_CALIBRATED
        assert 0 <= batch.dropped_component <= 3
        assert len(data) <= 90, "one frame's payload"
        rebuilt = rebuild(batch)
        assert len(rebuilt) == len(inputs), (len(rebuilt), len(inputs))
        for q, expected in zip(rebuilt, inputs):
            worst = max(worst, angle_deg(q, expected))
        next_index += len(rebuilt)
        batches += 1
        samples += len(rebuilt)
        octets += len(data)
    assert samples == 2000, samples
    assert batches > 2000 // 32, "the jumps end batches early"
    assert worst < 0.05, worst
    print(f"{batches} batches, {samples} samples, {octets / samples:.2f} octets/sample, worst {worst:.4f} deg")


if __name__ == "__main__":
    main()
