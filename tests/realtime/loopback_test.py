"""Real-time runs over loopback: solo12_run against solo12_board_emulator, each process started and
stopped here, every wait bounded. Outcomes are asserted (no fall, the damping latency measured on the
board's clock, packets refused); tick overruns are counted and reported, not asserted (a loaded machine
makes them, and the point is that they are survived and counted).

Run by ctest (realtime.*) with SOLO_BIN_DIR and SOLO_TEST_SCRATCH set; RUN_SERIAL: a real-time test
does not share the machine with another test. Each test first measures whether this machine can give
the two processes the CPU their 1 kHz loops need; when it cannot (other load beside the suite), the test
is skipped with the measured reason instead of failing for the load.
"""
import json
import os
import random
import select
import signal
import socket
import struct
import subprocess
import time
import zlib

import pytest

BIN = os.environ.get("SOLO_BIN_DIR", "build/bin")
SCRATCH = os.environ.get("SOLO_TEST_SCRATCH", "/tmp/solo12-realtime")

MAGIC, VERSION = 0x50323153, 1
COMMAND_BYTES, SENSOR_BYTES = 262, 172


# A probe that spins for PROBE_SECONDS must get at least this share of one core, on every core a run uses
# (the controller's tick and MPC threads, the emulator's cycle): else the machine is too busy for 1 kHz.
PROBE_SECONDS, MIN_CPU_SHARE = 0.3, 0.85


def cpu_share_per_core(cores=2):
    """The least CPU share that `cores` processes spinning at once get over PROBE_SECONDS (0..1)."""
    def spin(conn):
        wall0, cpu0 = time.monotonic(), time.process_time()
        while time.monotonic() - wall0 < PROBE_SECONDS:
            pass
        conn.send((time.process_time() - cpu0) / (time.monotonic() - wall0))
    import multiprocessing
    ctx = multiprocessing.get_context("fork")
    pipes = [ctx.Pipe() for _ in range(cores)]
    procs = [ctx.Process(target=spin, args=(child,)) for _, child in pipes]
    for p in procs:
        p.start()
    shares = [parent.recv() for parent, _ in pipes]
    for p in procs:
        p.join()
    return min(shares)


@pytest.fixture(autouse=True)
def machine_can_keep_real_time():
    share = cpu_share_per_core(2)
    load = os.getloadavg()[0]
    if share < MIN_CPU_SHARE:
        pytest.skip("this machine is too busy for 1 kHz timing: two spinning probes got %.2f of a core each "
                    "(need %.2f; 1-minute load %.1f on %d cores)" % (share, MIN_CPU_SHARE, load, os.cpu_count()))


def free_port():
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def folder(name):
    path = os.path.join(SCRATCH, name)
    os.makedirs(path, exist_ok=True)
    return path


def wait_for_line(proc, needle, timeout):
    """Reads proc's stdout until a line containing needle (returned) or the timeout (None)."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        ready, _, _ = select.select([proc.stdout], [], [], 0.2)
        if ready:
            line = proc.stdout.readline()
            if not line:
                return None
            proc.lines.append(line)
            if needle in line:
                return line
    return None


class Emulator:
    def __init__(self, name, *args):
        self.port = free_port()
        self.out = folder(name + "-board")
        self.proc = subprocess.Popen(
            [os.path.join(BIN, "solo12_board_emulator"), "--port", str(self.port), "--out", self.out, *args],
            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        self.proc.lines = []
        assert wait_for_line(self.proc, "listening on", 30), "the emulator did not start:\n" + "".join(self.proc.lines)

    def stop(self):
        self.proc.send_signal(signal.SIGTERM)
        rest, _ = self.proc.communicate(timeout=30)
        self.proc.lines.append(rest)
        assert self.proc.returncode == 0, "".join(self.proc.lines)
        with open(os.path.join(self.out, "summary.json")) as f:
            return json.load(f)

    def kill(self):
        if self.proc.poll() is None:
            self.proc.kill()
            self.proc.wait(timeout=10)


def start_run(name, board, solver="ddp", duration=None, local_port=None, variant="footsteps"):
    out = folder(name + "-controller")
    cmd = [os.path.join(BIN, "solo12_run"), "--board", "127.0.0.1:%d" % board.port, "--solver", solver,
           "--variant", variant, "--out", out]
    if duration is not None:
        cmd += ["--duration", str(duration)]
    if local_port is not None:
        cmd += ["--local-port", str(local_port)]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    proc.lines = []
    return proc, out


def finish_run(proc, out, timeout=60):
    rest, _ = proc.communicate(timeout=timeout)
    proc.lines.append(rest)
    log = "".join(proc.lines)
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    print(log)
    print("tick period p50 %.3f p99 %.3f max %.3f ms, overruns %d of %d ticks" % (
        1e3 * summary["period_s"]["p50"], 1e3 * summary["period_s"]["p99"], 1e3 * summary["period_s"]["max"],
        summary["overruns"], summary["ticks"]))
    return proc.returncode, summary, log


def travelled(board_out):
    rows = [line.split(",") for line in open(os.path.join(board_out, "truth.csv")).read().splitlines()[1:]]
    enabled = [r for r in rows if r[1] == "enabled"]
    return float(enabled[-1][2]) - float(enabled[0][2])


def walk(name, solver, *emulator_args, duration=None):
    board = Emulator(name, *emulator_args)
    try:
        proc, out = start_run(name, board, solver=solver, duration=duration)
        code, summary, log = finish_run(proc, out, timeout=90)
        board_summary = board.stop()
    finally:
        board.kill()
    return code, summary, board_summary, board.out, log


@pytest.mark.parametrize("solver", ["ddp", "ipopt"])
def test_a_ten_second_real_time_walk_over_loopback(solver):
    code, s, b, board_out, log = walk("walk-" + solver, solver)
    assert code == 0, log
    assert s["completed"] and s["walked_s"] >= 10.0
    assert s["mpc"] == "footsteps-" + solver
    assert not b["fell"], b
    assert b["timeouts"] == 0 and b["min_height_m"] > 0.15
    assert travelled(board_out) > 2.5  # the forward scenario: 0.8 m/s at its peak
    assert s["ticks"] == 10500 and "overruns" in s and "p99" in s["period_s"]
    assert s["link"]["refused_total"] == 0
    print("watchdog episodes: %d (a loaded machine can starve the control thread; counted, not asserted)" % s["watchdog_fired"])
    assert s["mpc_updates"] >= 500
    for f in ("timeseries.csv", "mpc.csv", "tick_timing.csv", "tick_jitter.svg", "config.yaml", "metadata.json"):
        assert os.path.getsize(os.path.join(os.path.dirname(board_out), "walk-%s-controller" % solver, f)) > 0
    rows = open(os.path.join(os.path.dirname(board_out), "walk-%s-controller" % solver, "timeseries.csv")).read().splitlines()
    assert len(rows) == 10501 - s["dropped_rows"]


def test_five_percent_packet_loss_and_two_ms_latency_keep_it_walking():
    code, s, b, board_out, log = walk("lossy", "ipopt", "--loss", "0.05", "--latency-ms", "2", "--seed", "3")
    assert code == 0, log
    assert s["completed"] and not b["fell"], b
    assert b["timeouts"] == 0
    assert 0.03 < b["dropped_in"] / b["datagrams_in"] < 0.07
    assert 0.03 < b["dropped_out"] / b["cycles"] < 0.07
    assert s["link"]["reads_without_new"] > 200  # the controller reused a sensor packet that did not come
    assert b["packet_loss"] > 0  # the board saw the command indices jump
    assert travelled(board_out) > 2.5


def test_the_board_damps_within_50_ms_of_the_controller_being_killed():
    board = Emulator("killed")
    try:
        proc, out = start_run("killed", board, solver="ddp")
        assert wait_for_line(board.proc, "-> enabled", 30), "".join(board.proc.lines)
        time.sleep(2.0)  # walking
        proc.kill()
        proc.wait(timeout=10)
        assert wait_for_line(board.proc, "enabled -> timed out", 10), "".join(board.proc.lines)
        b = board.stop()
    finally:
        board.kill()
    assert b["timeouts"] == 1
    assert b["timeout_latency_s"] <= 0.050, b  # from the last valid command, on the board's clock
    assert b["final_state"] == "timed out"
    assert not b["fell"]


def test_the_controller_stops_and_disables_the_board_when_the_link_falls_silent():
    board = Emulator("silent")
    try:
        proc, out = start_run("silent", board, solver="ddp")
        assert wait_for_line(board.proc, "-> enabled", 30), "".join(board.proc.lines)
        time.sleep(1.5)
        board.proc.send_signal(signal.SIGSTOP)  # the board freezes: no sensor packet arrives any more
        code, summary, log = finish_run(proc, out, timeout=30)
        board.proc.send_signal(signal.SIGCONT)
        # resumed, the board acts on the queued damping command or times out at its next cycle; stopped
        # before that cycle (a SIGTERM right after the SIGCONT), it would still report "enabled"
        left = wait_for_line(board.proc, "enabled -> ", 10)
        b = board.stop()
    finally:
        board.kill()
    assert left, "the board never left 'enabled' after it resumed:\n" + "".join(board.proc.lines)
    assert code == 1, log
    assert not summary["completed"]
    assert summary["error"].startswith("link lost: no valid sensor packet"), summary["error"]
    age_ms = float(summary["error"].split(" for ")[1].split(" ms")[0])
    # link_timeout 50 ms, detected at the next tick (51 ms measured); the bound leaves room for a loaded machine
    assert 50.0 <= age_ms <= 100.0, summary["error"]
    assert b["final_state"] in ("disabled", "timed out"), b  # told to damp, or timed out while frozen
    assert 1.0 < summary["walked_s"] < 3.0


def command_packet(session, index, values=None, enable=1, timeout=20, version=VERSION, kind=1, length=248):
    values = values if values is not None else [0.0] * 36 + [3.0] * 12 + [0.3] * 12
    body = struct.pack("<IHBBH", MAGIC, version, kind, 0, length) + struct.pack("<HIBB", session, index, enable, timeout)
    body += struct.pack("<60f", *values)
    return body + struct.pack("<I", zlib.crc32(body))


def sensor_packet(session, index, bad_value=False):
    body = struct.pack("<IHBBH", MAGIC, VERSION, 2, 0, 158) + struct.pack("<HIIHBB", session, index, 0, 0, 1, 0)
    body += struct.pack("<d", float("nan") if bad_value else 0.0) + struct.pack("<34f", *([0.0] * 24 + [1.0] + [0.0] * 9))
    return body + struct.pack("<I", zlib.crc32(body))


def fuzz_commands(rng, n):
    """Datagrams none of which may be applied: random bytes, flipped bits, and checksum-valid packets
    with a bad version, type, length, enable flag, NaN or negative gain; sizes from 0 to 600 bytes."""
    good = command_packet(rng.randrange(65536), 1)
    out = []
    for i in range(n):
        k = i % 8
        if k == 0:
            out.append(bytes(rng.randrange(256) for _ in range(rng.randrange(601))))
        elif k == 1:
            b = bytearray(good)
            b[rng.randrange(len(b))] ^= 1 << rng.randrange(8)
            out.append(bytes(b))
        elif k == 2:
            out.append(command_packet(1, i, version=2))
        elif k == 3:
            out.append(command_packet(1, i, kind=2))
        elif k == 4:
            out.append(command_packet(1, i, enable=2))
        elif k == 5:
            v = [0.0] * 36 + [3.0] * 12 + [0.3] * 12
            v[rng.randrange(60)] = float("nan")
            out.append(command_packet(1, i, values=v))
        elif k == 6:
            v = [0.0] * 36 + [3.0] * 12 + [0.3] * 12
            v[36 + rng.randrange(24)] = -1.0
            out.append(command_packet(1, i, values=v))
        else:
            out.append(good[: rng.randrange(len(good))])
    return out


def test_fuzzed_packets_are_refused_counted_and_never_applied():
    rng = random.Random(12)
    board = Emulator("fuzz-board")
    sent = 0
    try:
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
            for datagram in fuzz_commands(rng, 4000):
                s.sendto(datagram, ("127.0.0.1", board.port))
                sent += 1
                if sent % 50 == 0:
                    time.sleep(0.005)  # within the socket's buffer
        time.sleep(0.2)
        b = board.stop()
    finally:
        board.kill()
    assert b["datagrams_in"] == sent
    assert b["commands_accepted"] == 0 and b["enabled_cycles"] == 0
    assert b["refused_total"] == sent
    assert b["final_state"] == "idle"
    for kind in ("size", "version", "type", "checksum", "value"):
        assert b["refused"][kind] > 0, b["refused"]


def test_fuzz_at_both_ends_during_a_walk_is_refused_and_the_walk_goes_on():
    rng = random.Random(5)
    board = Emulator("fuzz-walk")
    controller_port = free_port()
    try:
        proc, out = start_run("fuzz-walk", board, solver="ddp", duration=4, local_port=controller_port)
        assert wait_for_line(board.proc, "-> enabled", 30), "".join(board.proc.lines)
        commands = fuzz_commands(rng, 1500)
        sensors = []
        for i in range(1500):
            p = bytearray(sensor_packet(rng.randrange(65536), i, bad_value=(i % 3 == 0)))
            if i % 3 == 1:
                p[rng.randrange(len(p))] ^= 1 << rng.randrange(8)
            sensors.append(bytes(p))  # a wrong session, a NaN, or a flipped bit: all refused
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
            for c, p in zip(commands, sensors):
                s.sendto(c, ("127.0.0.1", board.port))
                s.sendto(p, ("127.0.0.1", controller_port))
                time.sleep(0.001)
        code, summary, log = finish_run(proc, out)
        b = board.stop()
    finally:
        board.kill()
    assert code == 0, log
    assert summary["completed"]
    assert summary["link"]["refused_total"] == 1500, summary["link"]
    assert b["refused_total"] == 1500 and b["bad_packet_cycles"] == 0  # a stranger's packets do not damp
    assert not b["fell"] and b["timeouts"] == 0
