"""A sweep folder's files, for scripts/sweep: the manifest, each run's state from its status
file, log and run folder, the locks that keep one runner per folder and one process per run,
CPU-time rows, and restore (runs finished elsewhere taken as finished). See scripts/sweep's
docstring for what the files mean."""
import errno
import fcntl
import json
import os
import re
import shlex
import shutil
import subprocess
import sys
import tempfile


def fail(msg):
    print("sweep: " + msg, file=sys.stderr)
    sys.exit(2)


def write_atomic(path, text):
    """path holds text (str or bytes) whole, or what it held before: never a part of it."""
    os.makedirs(os.path.dirname(path), exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=os.path.dirname(path), prefix=".tmp.")
    with os.fdopen(fd, "wb" if isinstance(text, bytes) else "w") as f:
        f.write(text)
    os.chmod(tmp, 0o644)  # mkstemp's 0600 would hide the files from others on a cluster
    os.replace(tmp, path)


def try_lock(path):
    """An open file holding an exclusive flock on `path` (made if needed), or None if another
    process holds it. The kernel releases it when the holder dies, however it dies; a child
    started with close_fds (subprocess's default) does not inherit it."""
    os.makedirs(os.path.dirname(path), exist_ok=True)
    f = open(path, "a+")
    try:
        fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError as e:
        f.close()
        if e.errno in (errno.EWOULDBLOCK, errno.EAGAIN):
            return None
        raise
    f.seek(0)
    f.truncate()
    f.write(f"{os.getpid()}\n")
    f.flush()
    return f


def holder(path):
    """The pid a lock file names, if another process holds its lock; else None (only reads)."""
    try:
        f = open(path)
    except OSError:
        return None
    with f:
        try:
            fcntl.flock(f, fcntl.LOCK_SH | fcntl.LOCK_NB)
        except OSError:
            return f.read().strip() or "unknown"
        fcntl.flock(f, fcntl.LOCK_UN)
    return None


def live_array(d):
    """The Slurm job array last submitted into d, if any of its tasks is queued or running."""
    try:
        with open(os.path.join(d, "slurm", "last_job")) as f:
            job = f.read().strip()
    except OSError:
        return None
    try:
        out = subprocess.run(["squeue", "-h", "-j", job, "-o", "%i"], capture_output=True,
                             text=True, timeout=60)
    except (OSError, subprocess.TimeoutExpired):
        return None  # no Slurm here: the array cannot be live on this machine
    return job if out.returncode == 0 and out.stdout.strip() else None


def refuse_second_runner(d):
    """One runner per sweep folder: exits 2 naming a live local runner or Slurm array."""
    pid = holder(os.path.join(d, "sweep.lock"))
    if pid:
        fail(f"{d}: a local sweep is running in it (pid {pid}); one runner per sweep folder")
    job = live_array(d)
    if job:
        fail(f"{d}: Slurm job array {job} has runs queued or running in it; one runner per sweep "
             f"folder (wait for it, or scancel {job})")


def manifest(d):
    with open(os.path.join(d, "manifest.txt")) as f:
        return [shlex.split(line) for line in f if line.strip()]


def run_dir_of(argv):
    return argv[argv.index("--run-dir") + 1]


def state(d, i, argv, own=False):
    """running (a runner holds its line's lock; `own`: the caller is that runner), finished,
    paused (at its step), failed (with its status), unfinished (has a checkpoint), interrupted
    (stopped before its first checkpoint: starts again from step 0), or new. Only reads."""
    status_file = os.path.join(d, "status", str(i))
    run_dir = run_dir_of(argv)
    if not own and holder(os.path.join(d, "locks", str(i))):
        return "running"
    has_checkpoint = os.path.exists(os.path.join(run_dir, "checkpoint.bin"))
    if os.path.exists(status_file):
        code = open(status_file).read().strip()
        if code == "0" and (os.path.exists(os.path.join(run_dir, "policy.bin")) or
                            os.path.exists(os.path.join(run_dir, "restored"))):
            return "finished"
        # A paused run restored from its committed files has no checkpoint: it is at its step
        # for this stage, and a later stage runs it again from step 0 (run_one).
        if code.startswith("paused ") and (has_checkpoint or
                                           os.path.exists(os.path.join(run_dir, "restored"))):
            return code
        if code == "1" and diverged(d, i):
            code = "2"
        # Not a stop by a signal (a clean one: 130, 143; a kill: negative), which is retried.
        if code not in ("0", "130", "143") and not code.startswith("-"):
            return "failed " + code
    if has_checkpoint:
        return "unfinished"
    if last_step(argv) > 0:
        return "interrupted"
    return "new"


SETTLED = "failed 2"  # mdpo's exit 2: deterministic (see the module docstring)
HELD = 75  # EX_TEMPFAIL: the run's line or folder is another runner's now; no status recorded
DIVERGED = re.compile(r"^mdpo: step \d+: the .+ is (nan|infinite); stopped")


def diverged(d, i):
    """Whether run i's log ends with mdpo's stop on a NaN or infinite loss or coefficient."""
    return DIVERGED.match(last_log_line(d, i)) is not None


def held(d, i):
    """Whether run i's log ends with mdpo's refusal of a folder another process writes."""
    return last_log_line(d, i).endswith("one writer per run folder")


def last_log_line(d, i):
    try:
        with open(os.path.join(d, "logs", f"{i}.log"), "rb") as f:
            f.seek(0, os.SEEK_END)
            f.seek(max(0, f.tell() - 4096))
            lines = f.read().decode(errors="replace").strip().splitlines()
    except OSError:
        return ""
    return lines[-1] if lines else ""


def done(st, until):
    """Whether a run in state st needs nothing more in a stage ending at `until` (0: the end)."""
    return st == "finished" or (until > 0 and st.startswith("paused ") and
                                int(st.split()[1]) >= until)


def reached(d, i):
    """The latest stage that run i's committed folder reached (D/reached/<i>, written by restore
    --until; 0 if none). Those rows are committed, so when a later stage has run it again from
    step 0 and stopped it short of the stage, the stage is still done for it."""
    try:
        with open(os.path.join(d, "reached", str(i))) as f:
            return int(f.read())
    except (OSError, ValueError):
        return 0


def mark_reached(d, i, step):
    if step > reached(d, i):
        os.makedirs(os.path.join(d, "reached"), exist_ok=True)
        write_atomic(os.path.join(d, "reached", str(i)), f"{step}\n")


def stage_done(d, i, st, until):
    """What a stage ending at `until` leaves out: run i is done() or reached the stage before."""
    return done(st, until) or (until > 0 and reached(d, i) >= until)


def record_cpu(run_dir, start, cpu_s, wall_s, earlier=None):
    """Adds a row to run_dir/cpu.csv for one process of the run: the last step logged before it
    (where it resumed, to within one log interval), the last after it, and its CPU and wall
    seconds. progress.csv's time_s is wall time, which counts the time a run spent paused or
    sharing its core; CPU time is what a run costs. A new cpu.csv starts with `earlier` (the
    rows of the run's earlier attempt, if it started again from step 0)."""
    if not os.path.isdir(run_dir):  # refused before it made its folder
        return
    path = os.path.join(run_dir, "cpu.csv")
    try:
        with open(path) as f:
            text = f.read()
    except FileNotFoundError:
        text = earlier or "start_step,end_step,cpu_s,wall_s\n"
    text += f"{start},{last_step_in(run_dir)},{cpu_s:.3f},{wall_s:.3f}\n"
    write_atomic(path, text)


def last_step(argv):
    return last_step_in(run_dir_of(argv))


def last_step_in(run_dir, csv="progress.csv"):
    try:
        with open(os.path.join(run_dir, csv)) as f:
            rows = f.read().strip().splitlines()
        return int(rows[-1].split(",")[0]) if len(rows) > 1 else 0
    except (OSError, ValueError):
        return 0


def summary(d, lines):
    states = [state(d, i, a) for i, a in enumerate(lines)]
    finished = states.count("finished")
    paused = sum(s.startswith("paused") for s in states)
    failed = sum(s.startswith("failed") for s in states)
    steps = sum(last_step(a) for a in lines)
    return (f"{finished}/{len(lines)} finished, {paused} paused, {failed} failed, "
            f"{steps} env steps logged in all")


def budget_of(argv):
    """The run's total steps: its --total-timesteps, else its config.json's; None if neither."""
    if "--total-timesteps" in argv:
        return int(flag_of(argv, "--total-timesteps"))
    try:
        with open(os.path.join(run_dir_of(argv), "config.json")) as f:
            return int(json.load(f)["settings"]["total-timesteps"])
    except (OSError, ValueError, KeyError, TypeError):
        return None


def cpu_rows(run_dir):
    """(env steps, CPU seconds) over the rows of run_dir/cpu.csv; (0, 0) without one."""
    steps = cpu = 0.0
    try:
        with open(os.path.join(run_dir, "cpu.csv")) as f:
            for row in list(f)[1:]:
                start, end, cpu_s, _ = row.split(",")
                steps, cpu = steps + int(end) - int(start), cpu + float(cpu_s)
    except (OSError, ValueError):
        return 0.0, 0.0
    return steps, cpu


def left(d, lines):
    """What is left to run: env steps, and CPU hours at the rate the folder's cpu.csv rows give
    the run's algorithm on its task (else any algorithm on its task): a resume's reload counts,
    an evaluation counts. Runs whose budget or task's rate is unknown are said apart."""
    rates = {}  # (algo, env) and (None, env): [steps, cpu]
    for argv in lines:
        steps, cpu = cpu_rows(run_dir_of(argv))
        for key in ((algo_of(argv), flag_of(argv, "--env")), (None, flag_of(argv, "--env"))):
            r = rates.setdefault(key, [0.0, 0.0])
            r[0], r[1] = r[0] + steps, r[1] + cpu
    steps_left = hours = 0.0
    no_budget = no_rate = 0
    for i, argv in enumerate(lines):
        budget, st = budget_of(argv), state(d, i, argv)
        if st == "finished" or st.startswith("failed"):
            continue
        # Without a checkpoint a run starts again from step 0 (restored, interrupted, new).
        has_checkpoint = os.path.exists(os.path.join(run_dir_of(argv), "checkpoint.bin"))
        at = last_step(argv) if has_checkpoint else 0
        if budget is None:
            no_budget += 1
            continue
        steps_left += max(budget - at, 0)
        env = flag_of(argv, "--env")
        known = [r for r in (rates.get((algo_of(argv), env)), rates.get((None, env)))
                 if r and r[0] > 0 and r[1] > 0]
        if known:
            hours += max(budget - at, 0) * known[0][1] / known[0][0] / 3600
        else:
            no_rate += 1
    text = f"left: {int(steps_left)} env steps, about {hours:.1f} CPU hours at the rates of cpu.csv"
    if no_rate:
        text += f" ({no_rate} runs' hours not counted: no cpu.csv of their task yet)"
    return text + (f"; {no_budget} runs of unknown budget not counted" if no_budget else "")


def seed_of(argv):
    return int(argv[argv.index("--seed") + 1])


def algo_of(argv):
    return os.path.basename(run_dir_of(argv)).split("__")[0]


def flag_of(argv, name):
    return argv[argv.index(name) + 1] if name in argv else None


def restore(d, src, commit, until=0):
    """Marks as finished the runs of D that finished in src, and with `until` as paused the runs
    that reached that step there (the module docstring)."""
    taken = 0
    for i, argv in enumerate(manifest(d)):
        run_dir = run_dir_of(argv)
        name = os.path.basename(run_dir)
        from_dir = os.path.join(src, name)
        if not os.path.isdir(from_dir):
            continue
        try:
            with open(os.path.join(from_dir, "config.json")) as f:
                cfg = json.load(f)
            settings, made_by = cfg["settings"], cfg["mdpo"]["git_commit"]
            budget = int(settings["total-timesteps"])
        except (OSError, ValueError, KeyError, TypeError) as e:
            fail(f"{from_dir}/config.json: not a run's config ({e})")
        for flag, key in (("--seed", "seed"), ("--env", "env"), ("--total-timesteps",
                                                                  "total-timesteps")):
            ours = flag_of(argv, flag)
            if ours is not None and ours != str(settings.get(key)):
                fail(f"{from_dir}: {key} {settings.get(key)}, but this sweep's run has {ours}")
        # A build of a checkout names its commit by 12 hex digits, a pinned one by 40.
        if commit and not any(len(made_by) >= 7 and (c.startswith(made_by) or
                                                     made_by.startswith(c))
                              for c in commit.split(",")):
            if not os.path.exists(run_dir):
                print(f"sweep: {name}: made by {made_by}, not {commit}: not restored")
            continue
        at = max(last_step_in(from_dir, "eval.csv"), last_step_in(from_dir))
        if until > 0 and at >= until:
            mark_reached(d, i, until)  # a run kept here that restarted from 0 is past the stage
        if os.path.exists(run_dir):
            continue  # kept: it runs on from where it is here
        failed = os.path.join(from_dir, "failed")
        if os.path.exists(failed):  # settled there (diverged): the same binary fails again here
            with open(failed) as f:
                why = f.read().strip()
            os.makedirs(os.path.join(d, "logs"), exist_ok=True)
            write_atomic(os.path.join(d, "logs", f"{i}.log"), f"restored from {from_dir}:\n{why}\n")
            code = "2"
        elif last_step_in(from_dir, "eval.csv") == budget or last_step_in(from_dir) == budget:
            code = "0"
        elif until > 0 and at >= until:
            code = f"paused {until}"  # at the stage there: it runs here only past the stage
        else:
            continue  # not finished there: it runs here from step 0
        # The status first: a run folder without it would start again from step 0.
        write_atomic(os.path.join(d, "status", str(i)), code + "\n")
        os.makedirs(os.path.dirname(run_dir), exist_ok=True)
        tmp = tempfile.mkdtemp(dir=os.path.dirname(run_dir), prefix=".restore.")
        for f in ("config.json", "progress.csv", "eval.csv", "cpu.csv"):
            if f != "cpu.csv" or os.path.exists(os.path.join(from_dir, f)):  # cpu.csv: if kept
                shutil.copyfile(os.path.join(from_dir, f), os.path.join(tmp, f))
        write_atomic(os.path.join(tmp, "restored"), os.path.abspath(from_dir) + "\n")
        os.chmod(tmp, 0o755)
        os.replace(tmp, run_dir)
        taken += 1
        what = {"0": "finished", "2": "failed (settled)"}.get(code, code)
        print(f"sweep: {name}: {what} in {from_dir}: restored")
    print(f"sweep: {taken} runs restored; {summary(d, manifest(d))}")
    return 0


