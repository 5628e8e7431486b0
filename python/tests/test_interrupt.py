"""Ctrl-C during a long call: KeyboardInterrupt arrives promptly, and a recording stays readable."""

import os
import signal
import subprocess
import sys
import textwrap
import time


def _child(script):
    """A Python child running `script` with Ctrl-C at its default: a shell that started this suite in the
    background (no job control) leaves SIGINT ignored, and Python installs no KeyboardInterrupt handler
    for a signal ignored at its start."""
    return subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, text=True, preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))


def test_sigint_interrupts_a_long_trial_and_the_recording_is_complete(tmp_path):
    path = tmp_path / "long.mcap"
    script = textwrap.dedent(f"""
        import sys, quadgait
        print("started", flush=True)
        try:
            quadgait.run_trial(duration=600.0, record={str(path)!r})
        except KeyboardInterrupt:
            print("interrupted", flush=True)
            sys.exit(3)
    """)
    child = _child(script)
    assert child.stdout.readline().strip() == "started"
    deadline = time.time() + 60
    while not (path.exists() and path.stat().st_size > 100_000):
        assert time.time() < deadline, "nothing recorded in 60 s"
        time.sleep(0.02)
    sent = time.time()
    os.kill(child.pid, signal.SIGINT)
    out, _ = child.communicate(timeout=60)
    assert child.returncode == 3 and "interrupted" in out
    assert time.time() - sent < 10.0, "KeyboardInterrupt stops the trial (it would run ~40 s more), not at its end"

    from mcap.reader import make_reader

    with open(path, "rb") as f:
        reader = make_reader(f)
        assert reader.get_summary() is not None, "the file has its summary section"
        topics = [c.topic for _, c, _ in reader.iter_messages(topics=["/summary"])]
    assert topics == ["/summary"]


def test_sigint_interrupts_a_local_sweep():
    script = textwrap.dedent("""
        import sys, quadgait
        print("started", flush=True)
        try:
            quadgait.sweep(speeds=[1.0], gaits=["trot"], terrains=["flat"], reps=4, duration=600.0, jobs=2)
        except KeyboardInterrupt:
            print("interrupted", flush=True)
            sys.exit(3)
    """)
    child = _child(script)
    assert child.stdout.readline().strip() == "started"
    time.sleep(1.0)
    sent = time.time()
    os.kill(child.pid, signal.SIGINT)
    out, _ = child.communicate(timeout=120)
    assert child.returncode == 3 and "interrupted" in out
    # Each trial is 600 s of simulation (a minute or more of computing): the trials in flight stop too.
    assert time.time() - sent < 10.0, "KeyboardInterrupt stops the trials in flight, not after them"


def test_the_gil_is_released_while_rust_simulates():
    import threading

    import quadgait

    ticks = []
    done = threading.Event()

    def count():
        while not done.is_set():
            ticks.append(1)
            time.sleep(0.001)

    counter = threading.Thread(target=count)
    counter.start()
    try:
        before = len(ticks)
        quadgait.run_trial(duration=2.0)
        during = len(ticks) - before
    finally:
        done.set()
        counter.join()
    # The trial takes a few hundred ms; a thread blocked on the GIL would not have counted at all.
    assert during > 20, f"the other thread counted {during} times during the trial"
