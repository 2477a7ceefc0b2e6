#!/usr/bin/python3
"""`bsn frame decode --key` / `bsn frame encode --key` end to end.

* IEEE 802.15.4-2006 Annex C.2.1 (beacon, MIC-64), C.2.2 (data, ENC) and
  C.2.3 (association request, ENC-MIC-64), key C0..CF: decoded with the key,
  the plaintext and mic_ok are the annex's;
* a tampered frame (one ciphertext bit, FCS redone) gives mic_ok false;
* several --key: the one that verifies is reported;
* encode -> decode round trip at every level 1-7 and key id mode 0-3, short
  sources with --src-ext, keys from JSON (security.key_hex);
* Wireshark's dissector (tshark), given the key, verifies and decrypts a frame
  that `bsn frame encode` secured;
* wrong arguments: a clear message and a non-zero exit.

Usage: frame_security_cli_test.py PATH_TO_BSN
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from cli_check import CliCheck  # noqa: E402

ANNEX_C_KEY = "c0c1c2c3c4c5c6c7c8c9cacbcccdcecf"
# 802.15.4-2006 Annex C.2.1-C.2.3 secured MPDUs without FCS, and the
# plaintext of their private payload (C.2.1: MIC only, the beacon payload
# 51525354 in clear; C.2.2: "abcd"; C.2.3: capability information 0xce).
ANNEX_C = [
    ("C.2.1 beacon MIC-64", "08d0842143010000000048deac020500000055cf000051525354223bc1ec841ab553", "51525354", True),
    ("C.2.2 data ENC", "69dc842143020000000048deac010000000048deac0405000000d43e022b", "61626364", None),
    ("C.2.3 command ENC-MIC-64", "2bdc842143020000000048deacffff010000000048deac060500000001d84fde529061f9c6f1",
     "ce", True),
]
NODE_EXT = "00:12:4b:00:00:00:10:00"


def with_fcs(hex_body):
    """Appends the 802.15.4 FCS (CRC-16/KERMIT, sent LSB first)."""
    crc = 0
    for b in bytes.fromhex(hex_body):
        crc ^= b
        for _ in range(8):
            crc = (crc >> 1) ^ 0x8408 if crc & 1 else crc >> 1
    return hex_body + "%02x%02x" % (crc & 0xff, crc >> 8)


def decode(cli, psdu_hex, *args):
    r = cli.run("frame", "decode", "--json", *args, psdu_hex)
    if r.returncode != 0:
        raise AssertionError("decode failed: %s" % r.stderr)
    return json.loads(r.stdout)


def main():
    cli = CliCheck(sys.argv[1])
    check = cli.check

    # Annex C.2 frames with their key.
    for name, body, plaintext, mic_ok in ANNEX_C:
        s = decode(cli, with_fcs(body), "--key", ANNEX_C_KEY)["security"]
        check(s["plaintext_payload_hex"] == plaintext, "%s: plaintext %s" % (name, s["plaintext_payload_hex"]))
        check(s["mic_ok"] is mic_ok, "%s: mic_ok %s" % (name, s["mic_ok"]))
        check(s["nonce_source"] == "ac:de:48:00:00:00:00:01", "%s: nonce source %s" % (name, s["nonce_source"]))
        # Without a key nothing is added (the JSON of docs/frame-json.md as before).
        s = decode(cli, with_fcs(body))["security"]
        check("mic_ok" not in s, "%s: mic_ok without --key" % name)

    # Tampered: one bit of C.2.3's ciphertext, FCS recomputed.
    body = ANNEX_C[2][1]
    octets = bytearray.fromhex(body)
    octets[len(octets) - 9] ^= 0x01  # the encrypted capability octet
    s = decode(cli, with_fcs(octets.hex()), "--key", ANNEX_C_KEY)["security"]
    check(s["mic_ok"] is False, "tampered C.2.3: mic_ok %s" % s["mic_ok"])
    check(s["plaintext_payload_hex"] is None, "tampered C.2.3: plaintext shown")
    # A tampered MIC-only frame (C.2.1 beacon payload) too.
    octets = bytearray.fromhex(ANNEX_C[0][1])
    octets[-9] ^= 0x80
    s = decode(cli, with_fcs(octets.hex()), "--key", ANNEX_C_KEY)["security"]
    check(s["mic_ok"] is False, "tampered C.2.1: mic_ok %s" % s["mic_ok"])

    # Wrong key alone fails; the right one among several is found.
    wrong = "c0c1c2c3c4c5c6c7c8c9cacbcccdcece"
    s = decode(cli, with_fcs(ANNEX_C[2][1]), "--key", wrong)["security"]
    check(s["mic_ok"] is False, "wrong key: mic_ok %s" % s["mic_ok"])
    s = decode(cli, with_fcs(ANNEX_C[2][1]), "--key", wrong, "--key", ANNEX_C_KEY)["security"]
    check(s["mic_ok"] is True and s["key"] == 1, "two keys: %s" % s)

    # encode -> decode at every level and key id mode, short source + --src-ext.
    key = "000102030405060708090a0b0c0d0e0f"
    plaintext = "0a0b0c0d0e0f10111213"
    base = {"mac": {"frame_type": 1, "ack_request": True, "pan_id_compression": True, "seq": 9,
                    "dst_pan": "0xabcd", "dst_addr": "0x0000", "src_addr": "0x0001", "payload_hex": plaintext}}
    sources = {0: [], 1: [], 2: ["--key-source", "01020304"], 3: ["--key-source", "0102030405060708"]}
    counter = 100
    for level in range(1, 8):
        for mode in range(4):
            counter += 1
            args = ["frame", "encode", "--key", key, "--level", str(level), "--key-id-mode", str(mode),
                    "--key-index", "3", "--frame-counter", str(counter), "--src-ext", NODE_EXT] + sources[mode]
            r = cli.run(*args, json.dumps(base))
            if r.returncode != 0:
                check(False, "encode level %d mode %d: %s" % (level, mode, r.stderr))
                continue
            psdu = r.stdout.strip()
            frame = decode(cli, psdu, "--key", key, "--src-ext", NODE_EXT)
            s = frame["security"]
            where = "round trip level %d mode %d" % (level, mode)
            check(frame["mac"]["fcs_ok"] and frame["error"] is None, where + ": bad frame")
            check(s["level"] == level and s["key_id_mode"] == mode and s["frame_counter"] == counter,
                  where + ": header %s" % s)
            check(s["plaintext_payload_hex"] == plaintext, where + ": plaintext %s" % s["plaintext_payload_hex"])
            check(s["mic_ok"] is (True if level != 4 else None), where + ": mic_ok %s" % s["mic_ok"])
            encrypted = level >= 4
            check((plaintext in frame["mac"]["payload_hex"]) != encrypted, where + ": payload in clear? %s" %
                  frame["mac"]["payload_hex"])
            # Another sender address in the nonce must not verify.
            if level != 4:
                s = decode(cli, psdu, "--key", key, "--src-ext", "00:12:4b:00:00:00:10:01")["security"]
                check(s["mic_ok"] is False, where + ": verified with the wrong nonce source")

    # Keys from the JSON (security.key_hex, src_ext), extended source in the frame.
    j = {"mac": {"frame_type": 1, "frame_version": 1, "security_enabled": True, "pan_id_compression": True,
                 "seq": 1, "dst_pan": "0xabcd", "dst_addr": "0x0000", "src_addr": NODE_EXT, "payload_hex": "c0ffee"},
         "security": {"level": 5, "key_id_mode": 1, "key_index": 1, "frame_counter": 7, "key_hex": key}}
    r = cli.run("frame", "encode", json.dumps(j))
    check(r.returncode == 0, "encode with security.key_hex: %s" % r.stderr)
    if r.returncode == 0:
        secured = r.stdout.strip()
        s = decode(cli, secured, "--key", key)["security"]
        check(s["plaintext_payload_hex"] == "c0ffee" and s["mic_ok"] is True, "JSON key round trip: %s" % s)
        # decode --json | encode (no key) gives back the same octets.
        full = decode(cli, secured)
        r = cli.run("frame", "encode", json.dumps(full))
        check(r.stdout.strip() == secured, "secured frame decode|encode round trip")

    # tshark verifies and decrypts a frame we secured.
    if shutil.which("tshark"):
        with tempfile.TemporaryDirectory() as tmp:
            pcap = os.path.join(tmp, "secured.pcap")
            j["security"]["key_hex"] = key
            j["mac"]["payload_hex"] = "48656c6c6f20424e53"
            r = cli.run("frame", "encode", "--pcap", pcap, json.dumps(j))
            check(r.returncode == 0, "encode --pcap: %s" % r.stderr)
            out = subprocess.run(
                ["tshark", "-r", pcap, "-o", 'uat:ieee802154_keys:"%s","1","No hash"' % key,
                 "--disable-protocol", "zbee_nwk", "--disable-protocol", "zbee_nwk_gp", "--disable-protocol", "lwm",
                 "--disable-protocol", "6lowpan", "-T", "json"], capture_output=True, text=True)
            check(out.returncode == 0, "tshark failed: %s" % out.stderr)
            packets = json.loads(out.stdout or "[]")
            check(len(packets) == 1, "tshark: %d packets" % len(packets))
            if packets:
                layers = packets[0]["_source"]["layers"]
                wpan = layers.get("wpan", {})
                text = json.dumps(layers)
                check("wpan.key_number" in text, "tshark did not use the key: %s" % text[:400])
                data = layers.get("data", {}).get("data.data", "").replace(":", "")
                check(data == "48656c6c6f20424e53", "tshark plaintext %r" % data)
                check(wpan.get("wpan.fcs_ok", wpan.get("wpan.fcs.status")) in ("1", "True", "true", None),
                      "tshark FCS %s" % wpan.get("wpan.fcs_ok"))
                check("_ws.malformed" not in text and "_ws.expert" not in json.dumps(wpan),
                      "tshark reports a problem: %s" % text[:400])
    else:
        print("tshark not installed: skipping the tshark check")

    # Wrong arguments: exit 2 and a message saying what was expected.
    frame = with_fcs(ANNEX_C[2][1])
    for args, expect in [
        (["frame", "decode", "--key", "c0c1", frame], "16 octets"),
        (["frame", "decode", "--key", "zz" * 16, frame], "--key"),
        (["frame", "decode", "--src-ext", NODE_EXT, frame], "--src-ext needs --key"),
        (["frame", "decode", "--key", key, "--src-ext", "00:12", frame], "EUI-64"),
        (["frame", "encode", "--level", "5", json.dumps(base)], "--key"),
        (["frame", "encode", "--key", key, "--level", "5", json.dumps(base)], "--src-ext"),
        (["frame", "encode", "--key", key, "--level", "9", "--src-ext", NODE_EXT, json.dumps(base)], "level"),
    ]:
        r = cli.run(*args)
        # 2 from the command's own checks; CLI11's range checks exit non-zero too.
        check(r.returncode != 0 and expect in r.stderr, "%s: rc %d, %r" % (args[:4], r.returncode, r.stderr))

    # Without --src-ext a short-source frame says why it was not decrypted.
    r = cli.run("frame", "encode", "--key", key, "--level", "5", "--key-id-mode", "1", "--key-index", "1",
                "--frame-counter", "1", "--src-ext", NODE_EXT, json.dumps(base))
    s = decode(cli, r.stdout.strip(), "--key", key)["security"]
    check(s["mic_ok"] is None and "--src-ext" in (s["decrypt_error"] or ""), "short source without --src-ext: %s" % s)

    cli.finish()


if __name__ == "__main__":
    main()
