#!/usr/bin/env python3
"""Boots one HIL guest under qemu-system (TCG) and serves it from the host side; the qemu command lines live here.

  vm.py --arch x86|arm64 --kernel K --initrd I --workdir D [--timeout S] [--fb]
        [--uart-file F [--uart-rate BPS] [--uart-gap BYTE:SECONDS]... [--uart-burst BYTE:COUNT]...]

Guest -> host (console lines, see tests/hil/guest/init.sh):
  HIL-REQ screendump NAME   the host writes D/NAME.ppm through the monitor (the framebuffer as shown)
  HIL-REQ powerdown         system_powerdown on the monitor: with -M virt,acpi=off this pulses PL061 line 3
  HIL-BEGIN name ... HIL-END name   saved as D/out/name;   HIL-UPTIME what seconds;   HIL-EXIT rc
IMU: the host-side paced feeder connects to the guest UART (x86: 16550 ttyS1; arm64: virtio console hvc0) once, for
the whole run (QEMU drops guest output while no client is connected), waits for the guest's READY line, then sends
the file at BPS bytes/s (QEMU does not apply the baud rate itself). --uart-gap stops sending for SECONDS before
byte offset BYTE; --uart-burst sends COUNT bytes from BYTE unpaced.
Writes D/console.log and D/result.json (exit code, boot times, wall time, bytes sent). Exit 0 when the guest
script exited 0, 1 otherwise (timeout included: qemu is killed).
"""
import argparse
import json
import os
import socket
import subprocess
import sys
import threading
import time

ROOT_ARGS = "quiet loglevel=3 panic=-1 vt.global_cursor_default=0"


def accel(a):
    """TCG; with --icount SHIFT the guest's clock advances 2^SHIFT ns per instruction while it runs (single-threaded
    TCG), so its frame rate slows with the host instead of the firmware falling behind the camera on a loaded
    machine: what the guest sees no longer depends on the host's load (sleep=on: idle time still passes in real
    time, so the host's paced UART and the guest agree on seconds while the guest idles). Measured: with shift=0
    the x86 guest did not reach /init in 240 s, so the tests do not use it (ARREG_HIL_ICOUNT=N to try)."""
    if a.icount is None:
        return ["-accel", "tcg,thread=multi"]
    return ["-accel", "tcg,thread=single", "-icount", f"shift={a.icount},sleep=on,align=off"]


def qemu_command(a, mon, uart):
    """The one place with the qemu command lines."""
    if a.arch == "x86":
        cmd = ["qemu-system-x86_64"] + accel(a) + ["-cpu", "max", "-smp", "2", "-m", "1024",
               "-kernel", a.kernel, "-initrd", a.initrd, "-append", "console=ttyS0 " + ROOT_ARGS,
               "-serial", "stdio", "-chardev", f"socket,id=uart1,path={uart},server=on,wait=off",
               "-serial", "chardev:uart1"]
        cmd += ["-vga", "std", "-display", "none"] if a.fb else ["-vga", "none", "-display", "none"]
    else:
        cmd = ["qemu-system-aarch64", "-M", "virt,acpi=off", "-cpu", "cortex-a72"] + accel(a) + [
               "-smp", "2", "-m", "1024", "-kernel", a.kernel, "-initrd", a.initrd,
               "-append", "console=ttyAMA0 " + ROOT_ARGS, "-display", "none", "-serial", "stdio",
               "-device", "virtio-serial-device",
               "-chardev", f"socket,id=vc0,path={uart},server=on,wait=off", "-device", "virtconsole,chardev=vc0"]
        if a.fb:
            cmd += ["-device", "bochs-display"]
    return cmd + ["-monitor", f"unix:{mon},server=on,wait=off", "-no-reboot"]


def connect_unix(path, deadline):
    while time.monotonic() < deadline:
        try:
            s = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
            s.connect(path)
            return s
        except OSError:
            time.sleep(0.05)
    raise TimeoutError(f"cannot connect to {path}")


def monitor(path, command):
    s = connect_unix(path, time.monotonic() + 5)
    s.settimeout(5)
    try:
        s.recv(4096)  # banner
        s.sendall((command + "\n").encode())
        time.sleep(0.3)
        s.recv(4096)
    except OSError:
        pass
    s.close()


class UartFeeder(threading.Thread):
    """One connection for the whole run; READY handshake; paced sending."""

    def __init__(self, path, data, rate, gaps, bursts, deadline):
        super().__init__(daemon=True)
        self.path, self.data, self.rate, self.deadline = path, data, rate, deadline
        self.gaps, self.bursts = dict(gaps), dict(bursts)
        self.sent, self.started, self.finished, self.error, self.ready_at = 0, None, None, None, None
        self.sock = None

    def run(self):
        try:
            self.sock = connect_unix(self.path, self.deadline)
            buf = b""
            while b"READY" not in buf:
                self.sock.settimeout(max(0.1, self.deadline - time.monotonic()))
                chunk = self.sock.recv(256)
                if not chunk:
                    raise ConnectionError("guest closed the UART before READY")
                buf += chunk
            self.ready_at = time.monotonic()
            self.send_all()
        except Exception as e:  # reported in result.json; the test fails on sent != expected
            self.error = str(e)

    def send_all(self):
        self.started = time.monotonic()
        t, i, step = self.started, 0, 16
        events = sorted(set(self.gaps) | set(self.bursts))
        while i < len(self.data):
            nxt = min([e for e in events if e > i] + [len(self.data)])
            if i in self.gaps:
                time.sleep(self.gaps[i])
                t = time.monotonic()
            if i in self.bursts:
                n = min(self.bursts[i], len(self.data) - i)
                self.sock.sendall(self.data[i:i + n])
                i += n
                self.sent = i
                t = time.monotonic()
                continue
            n = min(step, nxt - i)
            if self.rate > 0:
                t += n / self.rate
                delay = t - time.monotonic()
                if delay > 0:
                    time.sleep(delay)
            self.sock.sendall(self.data[i:i + n])
            i += n
            self.sent = i
        self.finished = time.monotonic()


def parse_pairs(values, kind):
    out = []
    for v in values or []:
        a, b = v.split(":")
        out.append((int(a), kind(b)))
    return out


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--arch", choices=["x86", "arm64"], required=True)
    p.add_argument("--kernel", required=True)
    p.add_argument("--initrd", required=True)
    p.add_argument("--workdir", required=True)
    p.add_argument("--timeout", type=float, default=120)
    p.add_argument("--fb", action="store_true")
    p.add_argument("--icount", type=int, default=None, help="instruction-counted guest clock, 2^N ns each")
    p.add_argument("--uart-file")
    p.add_argument("--uart-rate", type=float, default=11520)
    p.add_argument("--uart-gap", action="append")
    p.add_argument("--uart-burst", action="append")
    a = p.parse_args()
    d = os.path.abspath(a.workdir)
    os.makedirs(os.path.join(d, "out"), exist_ok=True)
    mon, uart = os.path.join(d, "mon.sock"), os.path.join(d, "uart.sock")
    for f in (mon, uart):
        if os.path.exists(f):
            os.unlink(f)
    cmd = qemu_command(a, mon, uart)
    with open(os.path.join(d, "qemu_cmd.txt"), "w") as f:
        f.write(" ".join(cmd) + "\n")
    t0 = time.monotonic()
    deadline = t0 + a.timeout
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL)
    feeder = None
    if a.uart_file:
        with open(a.uart_file, "rb") as f:
            data = f.read()
        feeder = UartFeeder(uart, data, a.uart_rate, parse_pairs(a.uart_gap, float),
                            parse_pairs(a.uart_burst, int), deadline)
        feeder.start()
    killer = threading.Timer(a.timeout, proc.kill)
    killer.start()
    result = {"exit": None, "uptime": {}, "host_s": {}, "timeout": False}
    sections, current = {}, None
    with open(os.path.join(d, "console.log"), "w", errors="replace") as log:
        for raw in proc.stdout:
            line = raw.decode(errors="replace").rstrip("\r\n")
            log.write(line + "\n")
            log.flush()
            now = round(time.monotonic() - t0, 3)
            if current is not None:
                if line == f"HIL-END {current}":
                    with open(os.path.join(d, "out", current), "w") as f:
                        f.write("\n".join(sections[current]) + ("\n" if sections[current] else ""))
                    current = None
                else:
                    sections[current].append(line)
                continue
            words = line.split()
            if not words or not words[0].startswith("HIL-"):
                continue
            if words[0] == "HIL-BEGIN" and len(words) > 1:
                current = words[1]
                sections[current] = []
            elif words[0] == "HIL-UPTIME" and len(words) > 2:
                result["uptime"][words[1]] = float(words[2])
                result["host_s"][words[1]] = now
            elif words[0] == "HIL-EXIT":
                result["exit"] = int(words[1])
            elif words[0] == "HIL-REQ" and len(words) > 1:
                result["host_s"]["req_" + words[1]] = now
                if words[1] == "screendump" and len(words) > 2:
                    monitor(mon, f"screendump {os.path.join(d, words[2])}.ppm")
                elif words[1] == "powerdown":
                    monitor(mon, "system_powerdown")
    proc.wait()
    killer.cancel()
    result["wall_s"] = round(time.monotonic() - t0, 3)
    result["timeout"] = result["exit"] is None and result["wall_s"] >= a.timeout - 0.5
    if feeder:
        result["uart"] = {"bytes_total": len(feeder.data), "sent": feeder.sent, "error": feeder.error,
                          "send_s": round(feeder.finished - feeder.started, 3) if feeder.finished else None}
    with open(os.path.join(d, "result.json"), "w") as f:
        json.dump(result, f, indent=1)
    print(f"vm.py: {a.arch} exit={result['exit']} wall={result['wall_s']}s uptime={result['uptime']}"
          + (f" uart={result['uart']}" if feeder else ""), file=sys.stderr)
    return 0 if result["exit"] == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
