"""Long calls release the GIL: another Python thread runs while one poses, and
threads posing one rig at once get the results they would alone."""
import sys
import threading
import time

import numpy as np

import kinema
from conftest import BLOB, FIGURE


def another_thread_runs_during(call, seconds=20.0):
    """True when a spinning Python thread gets the GIL while `call` runs,
    calling it again and again for up to `seconds`.

    The switch interval is made huge, so the GIL changes hands only when a
    thread gives it up: the spinner can run only if `call` releases it. The
    limit is in time, not tries: on a loaded machine the spinner's thread may
    not be scheduled during hundreds of short calls (CI runs this beside other
    tests)."""
    counter, go = [0], threading.Event()

    def spin():
        go.wait()
        while counter[0] < 20000:
            counter[0] += 1

    interval = sys.getswitchinterval()
    spinner = threading.Thread(target=spin)
    spinner.start()
    sys.setswitchinterval(1000.0)
    try:
        go.set()
        deadline = time.monotonic() + seconds
        while time.monotonic() < deadline:
            call()
            if counter[0]:
                return True
        return False
    finally:
        sys.setswitchinterval(interval)
        spinner.join()


def test_pose_ik_and_gpu_skinning_release_the_gil(gpu):
    rig = kinema.load(FIGURE)
    assert another_thread_runs_during(lambda: rig.pose(time=1.0))
    assert another_thread_runs_during(lambda: rig.pose(time=1.0, device="gpu", gpu=gpu))
    assert another_thread_runs_during(lambda: rig.ik(targets={7: rig.tips()[7] + 0.1}, max_iterations=5))
    assert another_thread_runs_during(lambda: kinema.load(FIGURE))


def test_a_call_that_holds_the_gil_is_caught():
    # The check itself can fail: a pure-Python call keeps the GIL.
    small = np.random.default_rng(1).random(1000)
    assert not another_thread_runs_during(lambda: sorted(small.tolist()), seconds=0.5)


def test_threads_posing_one_rig_at_once_get_what_each_would_alone(gpu):
    rigs = [kinema.load(FIGURE), kinema.load(BLOB)]
    times = np.linspace(0.0, 2.0, 12)
    alone = {(r, d, t): rig.pose(time=t, device=d, gpu=gpu) for r, rig in enumerate(rigs)
             for d in ("cpu", "gpu") for t in times}
    results, errors = {}, []

    def work(r, device):
        try:
            for t in times:
                results[(r, device, t)] = rigs[r].pose(time=t, device=device, gpu=gpu)
        except Exception as error:  # reported below, never lost in the thread
            errors.append(error)

    threads = [threading.Thread(target=work, args=(r, d)) for r in range(2) for d in ("cpu", "gpu") for _ in range(2)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    assert not errors
    for key, value in alone.items():
        np.testing.assert_array_equal(results[key], value)
