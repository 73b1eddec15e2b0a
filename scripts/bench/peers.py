#!/usr/bin/env python3
"""Side-by-side robot steps/s of four implementations of MODEL.md §1-§4 (issue 10).

On one genome (a random 9-hidden network, every connection site occupied with P = 0.5,
hidden types P = 0.5: the network bench's kind of network) and one inputs table (the bench's
"trial" regime: light s0-s2 ~ U[0.1, 0.5], IR s3-s5 ~ U[0, 0.1], a fresh row per robot step),
both written to files so that every implementation reads the same:

  (a) fast       this project's kernel (`snn_network::network::Network`), through
                 target/release/examples/kernel_rate --kernel fast;
  (b) reference  the plain reference kernel of snn_controller_node/network/tests/reference/, through
                 the same example with --kernel reference;
  (c) numpy      MODEL.md §1-§4 vectorised over neurons and synapses, written below;
  (d) brian2     Brian2 (runtime mode, cython target by default), one long run with a
                 network_operation setting the inputs once per robot step.

First every implementation's per-robot-step output spike counts over the whole table are
compared with (a)'s, exactly (and (a)'s with the release `snn_controller_node simulate`
binary's); only if all agree are they timed. Prints a markdown table of robot steps/s.

Usage (from the repository root, after scripts/python-env.sh and
`cargo build --release -p snn_controller_node -p snn_network --bins --example kernel_rate`):

  .venv/bin/python scripts/bench/peers.py [--synapse unipolar,bipolar,constant]
      [--steps 2000] [--seed 1] [--rust-seconds 2] [--brian-target cython|numpy]
      [--target-dir DIR] [--work DIR]

Needs no network. Brian2's cython target compiles its code once (minutes on a loaded machine)
and caches it under ~/.cython/brian_extensions.
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

# MODEL.md §3 constants (the same literals as snn_network::network).
A, B, C, M_THETA = 0.3, 0.05, 0.0, 0.6
LS_ON_SPIKE, THETA_LS, S_N, DELTA_W = 3, 4, 4, 0.001
LRS, HRS, BIPOLAR_START = 0.9, 0.1, 0.5
STEPS = 21
H = 9

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


# ---------------------------------------------------------------- genome and inputs


def sites(h):
    """MODEL.md §1 connection sites, in the order of genome::sites."""
    for i in range(6):
        for j in range(h):
            yield f"i{i}", f"h{j}"
    for a in range(h):
        for b in range(h):
            if a != b:
                yield f"h{a}", f"h{b}"
    for a in range(h):
        for o in range(2):
            yield f"h{a}", f"o{o}"


def make_genome(synapse, seed):
    rng = np.random.default_rng(seed)
    hidden = [{"excitatory": bool(rng.random() < 0.5)} for _ in range(H)]
    connections = []
    for f, t in sites(H):
        if rng.random() < 0.5:
            connections.append({"from": f, "to": t, "weight": float(rng.random())})
    return {
        "version": 1,
        "synapse": synapse,
        "hidden": hidden,
        "connections": connections,
        "rates": {"mu": 0.1, "tau": 0.1, "omega": 0.1, "psi": 0.1},
    }


def make_inputs(steps, seed):
    rng = np.random.default_rng(seed + 1000)
    light = 0.1 + 0.4 * rng.random((steps, 3))
    ir = 0.1 * rng.random((steps, 3))
    return np.hstack([light, ir])


def write_inputs(path, rows):
    with open(path, "w") as f:
        f.write("s0,s1,s2,s3,s4,s5\n")
        for r in rows:
            f.write(",".join(repr(float(v)) for v in r) + "\n")


def read_inputs(path):
    with open(path) as f:
        next(f)
        return np.array([[float(v) for v in line.split(",")] for line in f if line.strip()])


def layout(genome):
    """Neuron indices (inputs 0-5, hidden 6.., outputs last), signs, synapses sorted by (post, pre)."""
    h = len(genome["hidden"])
    n = 6 + h + 2

    def index(ref):
        k = int(ref[1:])
        return {"i": k, "h": 6 + k, "o": 6 + h + k}[ref[0]]

    sign = np.ones(n)
    for p, hn in enumerate(genome["hidden"]):
        if not hn["excitatory"]:
            sign[6 + p] = -1.0
    syn = []
    for c in genome["connections"]:
        pre, post = index(c["from"]), index(c["to"])
        if c["from"][0] == "h" and c["to"][0] == "h":
            d = abs(int(c["from"][1:]) - int(c["to"][1:]))
        else:
            d = 1
        syn.append((post, pre, d, c["weight"]))
    syn.sort()
    post = np.array([s[0] for s in syn], dtype=np.intp)
    pre = np.array([s[1] for s in syn], dtype=np.intp)
    delay = np.array([s[2] for s in syn], dtype=np.intp)
    weight = np.array([s[3] for s in syn], dtype=np.float64)
    return n, sign, pre, post, delay, weight


def start_weights(genome, weight):
    return {
        "unipolar": np.full(len(weight), LRS),
        "bipolar": np.full(len(weight), BIPOLAR_START),
        "constant": weight.copy(),
    }[genome["synapse"]]


def rate(steps, t0, c0):
    """(robot steps per wall second, per CPU second) since perf_counter t0, process_time c0."""
    return steps / (time.perf_counter() - t0), steps / (time.process_time() - c0)


# ---------------------------------------------------------------- (c) numpy


class NumpyNet:
    """MODEL.md §3-§4, vectorised: spikes in flight are a ring of the last R steps' spike
    vectors; the input sum is a sequential cumulative sum over a (post, 1 + pre) matrix
    (a leading 0.0 column, then each presynaptic neuron in ascending order: §3.1's order)."""

    def __init__(self, genome):
        self.kind = genome["synapse"]
        n, sign, pre, post, delay, weight = layout(genome)
        self.n, self.sign, self.pre, self.post, self.delay = n, sign, pre, post, delay
        self.w = start_weights(genome, weight)
        self.sc = np.zeros(len(pre), dtype=np.int64)
        self.m = np.zeros(n)
        self.ls = np.zeros(n, dtype=np.int64)
        self.r = int(delay.max()) + 1 if len(delay) else 1
        self.hist = np.zeros((self.r, n), dtype=bool)
        self.mat = np.zeros((n, n + 1))
        self.col = pre + 1
        self.t = 0

    def robot_step(self, s):
        out = np.zeros(2, dtype=np.int64)
        pre, post = self.pre, self.post
        for _ in range(STEPS):
            t = self.t
            # 1. Input.
            arrived = self.hist[(t - self.delay) % self.r, pre]
            self.mat[post, self.col] = np.where(arrived, self.w * self.sign[pre], 0.0)
            current = np.cumsum(self.mat, axis=1)[:, -1]
            current[:6] = s
            # 2. Membrane, 3. Spike.
            m = self.m + ((current + A) - B * self.m)
            m = np.maximum(m, 0.0)
            spiked = m > M_THETA
            m[spiked] = C
            self.m = m
            self.ls[spiked] = LS_ON_SPIKE
            # 4. Send.
            self.hist[t % self.r] = spiked
            # 5. Plasticity.
            if self.kind != "constant":
                li, lj = self.ls[pre], self.ls[post]
                co = li + lj > THETA_LS
                if self.kind == "unipolar":
                    sc = np.where(co, self.sc + 1, np.maximum(self.sc - 1, 0))
                    toggle = sc == S_N
                    self.w = np.where(toggle, np.where(self.w == LRS, HRS, LRS), self.w)
                    sc[toggle] = 0
                    self.sc = sc
                else:
                    delta = np.where(lj > li, DELTA_W, -DELTA_W)
                    new = np.clip(self.w + delta, 0.0, 1.0)
                    self.w = np.where(co & (li != lj), new, self.w)
            # 6. Decay.
            self.ls = np.maximum(self.ls - 1, 0)
            out += spiked[-2:]
            self.t += 1
        return out


def run_numpy(genome, rows):
    net = NumpyNet(genome)
    t0, c0 = time.perf_counter(), time.process_time()
    counts = np.array([net.robot_step(r) for r in rows])
    return counts, rate(len(rows), t0, c0)


# ---------------------------------------------------------------- (d) brian2


def run_brian2(genome, rows, target):
    """One Brian2 network, one processing step per dt. Float-sensitive arithmetic (the
    membrane update, the bipolar step, the unipolar weight) is in user functions, which
    Brian2's sympy passes cannot reorder; the rest is integer arithmetic. The input sum is a
    summed variable over synapses created in (post, pre) order, so it adds in §3.1's order."""
    import brian2 as b2

    b2.prefs.codegen.target = target
    b2.prefs.codegen.loop_invariant_optimisations = False
    # Exact IEEE arithmetic: no -ffast-math, no FMA contraction.
    b2.prefs.codegen.cpp.extra_compile_args_gcc = ["-w", "-O3", "-ffp-contract=off", "-std=c++11"]
    b2.prefs.logging.console_log_level = "WARNING"
    b2.start_scope()
    b2.defaultclock.dt = 1 * b2.ms

    @b2.implementation(
        "cython",
        """
cdef double memb(double m, double I):
    cdef double v = m + ((I + 0.3) - 0.05 * m)
    return v if v > 0.0 else 0.0
""",
    )
    @b2.check_units(m=1, I=1, result=1)
    def memb(m, I):
        return np.maximum(m + ((I + A) - B * m), 0.0)

    @b2.implementation(
        "cython",
        """
cdef double bip(double w, double li, double lj):
    cdef double v
    if li + lj > 4.0 and li != lj:
        v = w + (0.001 if lj > li else -0.001)
        return 0.0 if v < 0.0 else (1.0 if v > 1.0 else v)
    return w
""",
    )
    @b2.check_units(w=1, li=1, lj=1, result=1)
    def bip(w, li, lj):
        new = np.clip(w + np.where(lj > li, DELTA_W, -DELTA_W), 0.0, 1.0)
        return np.where((li + lj > THETA_LS) & (li != lj), new, w)

    @b2.implementation(
        "cython",
        """
cdef double lrs_w(double lrs):
    return 0.9 if lrs > 0.5 else 0.1
""",
    )
    @b2.check_units(lrs=1, result=1)
    def lrs_w(lrs):
        return np.where(lrs > 0.5, LRS, HRS)

    n, sign, pre, post, delay, weight = layout(genome)
    kind = genome["synapse"]
    g = b2.NeuronGroup(
        n,
        """m : 1
        LS : integer
        s : 1
        sgn : 1 (constant)
        I_syn : 1
        cnt : integer""",
        threshold="m > 0.6",
        reset="m = 0.0\nLS = 3\ncnt += 1",
    )
    g.sgn = sign
    syn = b2.Synapses(
        g,
        g,
        """w : 1
        sc : integer
        lrs : integer
        arr : 1
        I_syn_post = w * sgn_pre * arr : 1 (summed)""",
        on_pre="arr = 1.0",
    )
    syn.connect(i=pre, j=post)
    assert np.array_equal(np.asarray(syn.i[:]), pre) and np.array_equal(np.asarray(syn.j[:]), post)
    # A spike at t is delivered (arr = 1) in the synapses slot of t + d - 1 and summed at the
    # start of t + d: §3.4's arrival at t + d.
    syn.delay = (delay - 1) * b2.ms
    syn.w = start_weights(genome, weight)
    syn.lrs = 1
    # Per processing step: summed variable (groups) -> membrane (groups, later) -> clear arr
    # -> threshold -> deliver arrivals -> reset -> plasticity -> LS decay.
    g.run_regularly("m = memb(m, s + I_syn)", when="groups", order=10)
    syn.run_regularly("arr = 0.0", when="after_groups")
    objects = [g, syn]
    if kind == "unipolar":
        objects.append(
            syn.run_regularly(
                """co = int(LS_pre + LS_post > 4)
                sc = co * (sc + 1) + (1 - co) * (sc - int(sc > 0))
                tg = int(sc == 4)
                lrs = lrs + tg * (1 - 2 * lrs)
                sc = sc * (1 - tg)
                w = lrs_w(lrs)""",
                when="end",
                order=0,
            )
        )
    elif kind == "bipolar":
        objects.append(syn.run_regularly("w = bip(w, LS_pre, LS_post)", when="end", order=0))
    g.run_regularly("LS = LS - int(LS > 0)", when="end", order=1)

    s_arr = g.variables["s"].get_value()
    cnt_arr = g.variables["cnt"].get_value()
    counts = []
    state = {"k": 0}

    @b2.network_operation(dt=STEPS * b2.ms, when="start")
    def drive():
        k = state["k"]
        if k > 0:
            counts.append(cnt_arr[n - 2 : n].copy())
            cnt_arr[:] = 0
        if k < len(rows):
            s_arr[:6] = rows[k]
        state["k"] = k + 1

    net = b2.Network(g, syn, drive, *g.contained_objects, *syn.contained_objects)
    net.run(STEPS * b2.ms)  # robot step 0: compiles (or loads the cache), not timed
    t0, c0 = time.perf_counter(), time.process_time()
    net.run((len(rows) - 1) * STEPS * b2.ms)
    r = rate(len(rows) - 1, t0, c0)
    counts.append(cnt_arr[n - 2 : n].copy())
    return np.array(counts), r


# ---------------------------------------------------------------- (a), (b) Rust


def run_rust(exe, kernel, genome_path, inputs_path, counts_path, seconds):
    out = subprocess.run(
        [exe, "--kernel", kernel, "--genome", genome_path, "--inputs", inputs_path,
         "--counts", counts_path, "--seconds", str(seconds)],
        check=True, capture_output=True, text=True,
    ).stdout
    report = json.loads(out.strip().splitlines()[-1])
    counts = np.loadtxt(counts_path, delimiter=",", skiprows=1, dtype=np.int64)[:, 1:]
    return counts, report


def simulate_counts(exe, genome_path, inputs_path):
    out = subprocess.run([exe, "simulate", "--genome", genome_path, "--inputs", inputs_path],
                         check=True, capture_output=True, text=True).stdout
    rows = [line.split(",") for line in out.strip().splitlines()[1:]]
    return np.array([[int(r[1]), int(r[2])] for r in rows], dtype=np.int64)


def compare(name, counts, ref):
    if counts.shape == ref.shape and np.array_equal(counts, ref):
        return f"{name}: identical ({len(ref)} robot steps)"
    if counts.shape != ref.shape:
        raise SystemExit(f"{name}: {counts.shape} counts, expected {ref.shape}")
    bad = np.nonzero((counts != ref).any(axis=1))[0]
    raise SystemExit(
        f"{name}: output spike counts differ at {len(bad)} of {len(ref)} robot steps, first at "
        f"step {bad[0]}: {counts[bad[0]].tolist()} vs {ref[bad[0]].tolist()}"
    )


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--synapse", default="unipolar,bipolar,constant")
    ap.add_argument("--steps", type=int, default=2000, help="robot steps in the inputs table")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--rust-seconds", type=float, default=2.0)
    ap.add_argument("--brian-target", default="cython", choices=["cython", "numpy"])
    ap.add_argument("--target-dir", default=os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target")))
    ap.add_argument("--work", default=None, help="where the genome, inputs and counts go (default: a temp dir)")
    args = ap.parse_args()

    kernel_rate = os.path.join(args.target_dir, "release", "examples", "kernel_rate")
    snn = os.path.join(args.target_dir, "release", "snn_controller_node")
    for exe in (kernel_rate, snn):
        if not os.access(exe, os.X_OK):
            sys.exit(f"{exe} missing: cargo build --release -p snn_controller_node -p snn_network --bins --example kernel_rate")
    work = args.work or tempfile.mkdtemp(prefix="snn-peers-")
    os.makedirs(work, exist_ok=True)
    import brian2

    rows_out = []
    for synapse in args.synapse.split(","):
        genome = make_genome(synapse, args.seed)
        gpath = os.path.join(work, f"{synapse}.genome.json")
        ipath = os.path.join(work, f"{synapse}.inputs.csv")
        with open(gpath, "w") as f:
            json.dump(genome, f, indent=1)
        write_inputs(ipath, make_inputs(args.steps, args.seed))
        rows = read_inputs(ipath)  # what the Rust side parses, bit for bit
        print(f"## {synapse}: {len(genome['connections'])} synapses, {len(rows)} robot steps; {gpath}", flush=True)

        fast, fast_rep = run_rust(kernel_rate, "fast", gpath, ipath, os.path.join(work, f"{synapse}.fast.csv"), args.rust_seconds)
        print(compare("snn_controller_node simulate vs fast", simulate_counts(snn, gpath, ipath), fast), flush=True)
        ref, ref_rep = run_rust(kernel_rate, "reference", gpath, ipath, os.path.join(work, f"{synapse}.reference.csv"), args.rust_seconds)
        print(compare("reference vs fast", ref, fast), flush=True)
        npc, np_r = run_numpy(genome, rows)
        print(compare("numpy vs fast", npc, fast), flush=True)
        bc, b_r = run_brian2(genome, rows, args.brian_target)
        print(compare(f"brian2 ({args.brian_target}) vs fast", bc, fast), flush=True)
        rust = lambda rep: (rep["steps_per_s"], rep["steps_per_cpu_s"])
        rows_out.append((synapse, len(genome["connections"]), rust(fast_rep), rust(ref_rep), np_r, b_r))

    print()
    print(f"| synapse (synapses) | this project | reference kernel | numpy {np.__version__} | Brian2 {brian2.__version__} ({args.brian_target}) |")
    print("|---|---|---|---|---|")
    cell = lambda r: f"{r[1]:,.0f} ({r[0]:,.0f})"
    for synapse, nsyn, *rates in rows_out:
        print(f"| {synapse} ({nsyn}) | " + " | ".join(cell(r) for r in rates) + " |")
    print("\nrobot steps per CPU second (per wall second in brackets); the output spike counts of every "
          f"robot step were checked identical first; load average {os.getloadavg()}")


if __name__ == "__main__":
    main()
