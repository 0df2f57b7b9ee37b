"""bestpick experiment: the statistics against known values, and the quick mode end to end (shapes of the
results, not particular values)."""

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import bestpick
from bestpick import experiments as experiment


def run_cli(*args):
    exe = Path(sys.executable).with_name("bestpick")
    command = [str(exe)] if exe.exists() else [sys.executable, "-m", "bestpick"]
    return subprocess.run(command + list(args), capture_output=True, text=True)


# --- statistics (scipy is not a dependency) -------------------------------------------------------------------


def test_student_t_matches_known_values():
    # Closed forms: df = 1 is Cauchy, P(|T| > 1) = 1/2; df = 2: P(|T| > t) = 1 - t / sqrt(2 + t^2).
    assert experiment.student_t_two_sided(1.0, 1) == pytest.approx(0.5, abs=1e-12)
    assert experiment.student_t_two_sided(2.0, 2) == pytest.approx(1 - 2 / math.sqrt(6), abs=1e-12)
    # Table values: the two-sided 5 % and 1 % points.
    assert experiment.student_t_two_sided(2.228139, 10) == pytest.approx(0.05, abs=1e-6)
    assert experiment.student_t_two_sided(2.626405, 99) == pytest.approx(0.01, abs=1e-6)
    assert experiment.student_t_two_sided(0.0, 5) == pytest.approx(1.0)
    # Far tails stay accurate (the paper's p = 7.55e-25 is of this kind): df = 1, P(|T| > t) ~ 2 / (pi t).
    assert experiment.student_t_two_sided(1e6, 1) == pytest.approx(2 / (math.pi * 1e6), rel=1e-6)
    assert 0 < experiment.student_t_two_sided(14.0, 99) < 1e-20


def test_betainc_symmetry_and_bounds():
    for a, b, x in [(0.5, 0.5, 0.3), (3.0, 0.5, 0.9), (50.0, 0.5, 0.99)]:
        assert experiment.betainc(a, b, x) == pytest.approx(1 - experiment.betainc(b, a, 1 - x), abs=1e-12)
    assert experiment.betainc(2.0, 1.0, 0.5) == pytest.approx(0.25)  # I_x(2, 1) = x^2
    with pytest.raises(bestpick.InputError):
        experiment.betainc(1.0, 1.0, 1.5)


def test_paired_t_test():
    a, b = [8, 9, 7, 10, 8, 9], [5, 6, 5, 6, 4, 7]
    t, p, df = experiment.paired_t_test(a, b)
    d = np.subtract(a, b)
    assert t == pytest.approx(d.mean() / (d.std(ddof=1) / math.sqrt(len(d))))
    assert df == 5 and 0 < p < 0.001
    assert experiment.paired_t_test([1, 2, 3], [1, 2, 3])[1] == 1.0
    assert experiment.paired_t_test([2, 3, 4], [1, 2, 3])[1] == 0.0
    assert experiment.paired_t_test([1], [2])[1] is None
    with pytest.raises(bestpick.InputError):
        experiment.paired_t_test([1, 2], [1])


def test_the_papers_table_4_7_gives_its_table_4_8():
    # The paper's sigma are the gamma fit's with alpha = 2 (mean / sqrt 2), and its "% of trials where more picks
    # found using {G}" counts ties: recomputed from Table 4.7 with the experiment's own code, to the printed digit.
    # (Its level-2 means, 3.47 and 29.1, do not match the printed 3.4 and 28.0.)
    piles = experiment.paper_table_4_7()
    assert len(piles) == 30
    summary = experiment.stereo_summary(piles, [1, 2, 3])
    for level, (mean_n, mean_g, sigma_n, sigma_g, percent) in experiment.PAPER["table_4_8"].items():
        m = summary[str(level)]
        assert round(m["percent_G_at_least"]) == percent
        if level == 2:
            continue
        assert round(m["mean_N"], 1) == mean_n and round(m["mean_G"], 1) == mean_g
        assert round(m["sigma_gamma_N"], 1) == sigma_n and round(m["sigma_gamma_G"], 1) == sigma_g
    observations = experiment.check_observations(piles, [1, 2, 3], summary)
    assert [o["holds"] for o in observations] == [True, True, False, True, True]  # 3: two ties at Q 0.049


def test_gamma_pdf_has_the_mean_it_is_given():
    trapezoid = getattr(np, "trapezoid", None) or np.trapz
    y = np.linspace(0, 200, 20001)
    density = experiment.gamma_pdf(y, 10.0)
    assert trapezoid(density, y) == pytest.approx(1.0, abs=1e-4)
    assert trapezoid(y * density, y) == pytest.approx(10.0, rel=1e-3)


# --- errors -------------------------------------------------------------------------------------------------------


def test_bad_arguments_are_one_line_errors_and_write_nothing(tmp_path):
    result = run_cli("experiment", "everything", "-o", str(tmp_path / "out"))
    assert result.returncode == 2
    assert result.stderr.strip().count("\n") == 0 and "bestpick: error:" in result.stderr
    result = run_cli("experiment", "grasps", "-o", str(tmp_path / "out"), "--seed", "-3")
    assert result.returncode == 2 and "seed" in result.stderr
    a_file = tmp_path / "a_file"
    a_file.write_text("x")
    result = run_cli("experiment", "grasps", "-o", str(a_file))
    assert result.returncode == 2 and "not a folder" in result.stderr
    assert result.stderr.strip().count("\n") == 0
    assert not (tmp_path / "out").exists()
    # --previous: a missing file, a file that is not JSON, JSON that is not a run's summary.
    not_json = tmp_path / "not.json"
    not_json.write_text("{ broken")
    not_summary = tmp_path / "other.json"
    not_summary.write_text('{"a": 1}')
    for path, words in (
        (tmp_path / "missing.json", "no such file"),
        (not_json, "summary.json"),
        (not_summary, "with 'run'"),
    ):
        result = run_cli("experiment", "grasps", "-o", str(tmp_path / "out"), "--previous", str(path))
        assert result.returncode == 2 and f"--previous {path}" in result.stderr and words in result.stderr, (
            result.stderr
        )
        assert result.stderr.strip().count("\n") == 0
        assert not (tmp_path / "out").exists()
    with pytest.raises(bestpick.InputError, match="seed"):
        experiment.run("grasps", tmp_path / "out2", seed=-1)
    with pytest.raises(bestpick.InputError, match="expected one of"):
        experiment.run("nothing", tmp_path / "out2")


# --- the quick mode, end to end ------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def quick_run(tmp_path_factory):
    pytest.importorskip("mujoco")
    pytest.importorskip("matplotlib")
    root = tmp_path_factory.mktemp("experiment")
    out = root / "results"
    # The committed report's summary as the previous run: the report gets its section on what changed.
    previous = Path(__file__).resolve().parents[2] / "docs" / "results" / "summary.json"
    result = run_cli(
        "experiment", "all", "-o", str(out), "--quick", "--cache", str(root / "cache"), "--previous", str(previous)
    )
    assert result.returncode == 0, result.stderr
    return out, json.loads((out / "summary.json").read_text()), result.stdout


def test_quick_run_writes_the_report_and_nothing_else(quick_run):
    out, summary, stdout = quick_run
    names = sorted(p.name for p in out.iterdir())
    assert names == sorted(["REPORT.md", "summary.json"] + summary["figures"])  # no staging folder left
    for name in summary["figures"]:
        assert name.endswith(".png") and (out / name).stat().st_size > 1000
    for figure in (
        "fig4_1_grasps.png",
        "fig4_3_sim_pile.png",
        "fig4_3_sim_pile_bin.png",
        "fig4_4_clear_picks.png",
        "figB_1_histograms.png",
        "noise_clear_picks.png",
    ):
        assert figure in summary["figures"]
    report = (out / "REPORT.md").read_text()
    for heading in (
        "Table 4.2",
        "Table 4.4",
        "Table 4.7",
        "Table 4.8",
        "observations",
        "cycle time",
        "Pose-estimation noise",
    ):
        assert heading in report
    assert "quick sizes" in report
    # --previous: the figures of the committed run beside this one's, and the causes.
    changes = report[report.index("## 6. What changed since the previous report") :]
    for row in (
        "| μ |",
        "| samples |",
        "| robust |",
        "Table 4.4 ground plane",
        "Table 4.4 walled bin",
        "stereo piles, level 1",
        "The filleted con-rod",
        "on a ground plane",
    ):
        assert row in changes, row
    assert "wrote" in stdout
    assert summary["run"]["quick"] is True


def test_quick_run_oracle(quick_run):
    """The oracle benchmark's quick version: per part and sensor, the measured and the oracle pile's counts, false
    clears checked against the true parts, and its report section."""
    out, summary, _ = quick_run
    o = summary["oracle"]
    assert list(o["parts"]) == ["t-bracket", "l-bracket", "con-rod"]
    for name, part in o["parts"].items():
        assert part["grasps"] > 0 and len(part["piles"]) == experiment.QUICK.oracle_piles
        for sensor in ("depth", "stereo"):
            r = part["summary"][sensor]
            pile = part["piles"][0][sensor]
            assert r["candidates"] == len(pile["candidates"]) >= 1, (name, sensor)
            assert all(v >= 0.5 for v in pile["visible"])
            assert r["with_pick_both"] <= min(r["with_pick_measured"], r["with_pick_oracle"])
            assert r["recall"] is None or 0 <= r["recall"] <= 1
            assert 0 <= r["false_clears"] <= r["planned"] == r["clear_picks_measured"]
            # A candidate the measured pile loses and the oracle keeps is named with what blocked it.
            for lost in pile["lost"]:
                assert lost["reason"] and lost["blocked"] in ("surface", "bin", "instances", "filters")
    report = (out / "REPORT.md").read_text()
    assert "against a perfect-perception oracle" in report and "| t-bracket | depth |" in report


def test_an_oracle_part_the_renderer_cannot_drop_is_refused(tmp_path):
    result = run_cli("experiment", "oracle", "-o", tmp_path / "out", "--quick", "--oracle-parts", "t-bracket,anvil")
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and "--oracle-parts: 'anvil' is no part the renderer can drop" in lines[0], result.stderr
    assert not (tmp_path / "out").exists()


def test_quick_run_grasps(quick_run):
    g = quick_run[1]["grasps"]
    f = g["funnel"]
    assert f["samples"] >= f["feasible"] >= f["stable"] >= f["robust"] > 0
    assert g["nominal"]["count"] == 12 and 0 <= g["nominal"]["stable"] <= 12
    assert 0 < g["best_Q"] <= 1
    assert g["parameters"]["mu"] == experiment.MU == quick_run[1]["run"]["mu"]
    # The funnel at mu 0.3, 0.5 and 1.0 (and GraspIt's metal-metal 0.2). The cones decide stability
    # only: every mu has the same samples and feasible ones, and a wider cone never loses a stable sample.
    rows = {row["mu"]: row for row in g["mu_sensitivity"]}
    assert {0.3, 0.5, 1.0} <= set(rows)
    assert len({row["funnel"]["feasible"] for row in rows.values()}) == 1
    stable = [rows[mu]["funnel"]["stable"] for mu in sorted(rows)]
    assert stable == sorted(stable)
    assert rows[experiment.MU]["funnel"] == f
    # A nominal grasp that is not robust is flagged and has Q = -1; its q is kept.
    for row in g["nominal"]["grasps"]:
        assert (row["Q"] >= 0) == row["robust"]
        assert row["stable"] == (row["feasible"] and row["q"] > 0)
        if row["robust"]:
            assert row["stable"]
    assert g["nominal"]["robust"] == sum(row["robust"] for row in g["nominal"]["grasps"])


@pytest.mark.parametrize("variant", ["ground", "bin"])
def test_quick_run_sim_piles(quick_run, variant):
    s = quick_run[1]["sim_piles"][variant]
    sizes = experiment.QUICK
    if variant == "ground":  # the thesis's ground plane: no part near the walls, so only the plane counts
        assert s["min_wall_margin"] >= 0.3
    assert len(s["piles"]) == sizes.sim_piles
    for pile in s["piles"]:
        for name in ("G", "N"):
            assert len(pile[f"clear_{name}"]) == sizes.sim_candidates
            assert pile[f"valid_{name}"] == sum(c > 0 for c in pile[f"clear_{name}"])
            assert 0 <= pile[f"valid_{name}"] <= sizes.sim_candidates
        # {N} has 12 grasps, {G} the top 10 % of the robust set: no candidate has more clear grasps than that.
        assert max(pile["clear_N"]) <= 12
        assert max(pile["clear_G"]) <= s["sizes"]["grasps_G"]
    # The summary is the piles' own statistics, recomputed here from the per-pile counts.
    valid_G = np.array([pile["valid_G"] for pile in s["piles"]], dtype=float)
    valid_N = np.array([pile["valid_N"] for pile in s["piles"]], dtype=float)
    assert s["mean_valid_G"] == pytest.approx(valid_G.mean()) and s["mean_valid_N"] == pytest.approx(valid_N.mean())
    assert s["std_valid_G"] == pytest.approx(valid_G.std(ddof=1))
    d = valid_G - valid_N
    assert s["df"] == sizes.sim_piles - 1
    if d.std(ddof=1) > 0:
        assert s["t"] == pytest.approx(d.mean() / (d.std(ddof=1) / np.sqrt(d.size)))
        assert 0 < s["p"] < 1
    else:  # no spread: p is 1 for equal means and 0 otherwise
        assert s["p"] == (1.0 if d.mean() == 0 else 0.0)
    assert s["piles_G_more"] + s["piles_equal"] + s["piles_N_more"] == sizes.sim_piles


def test_quick_run_stereo_piles(quick_run):
    s = quick_run[1]["stereo_piles"]
    sizes = experiment.QUICK
    levels = list(sizes.clearance)
    assert len(s["piles"]) == sizes.stereo_piles
    for pile in s["piles"]:
        assert len(pile["candidates"]) == sizes.stereo_candidates
        for name in ("N", "G"):
            counts = [pile["levels"][str(L)][name][0] for L in levels]
            assert counts == sorted(counts, reverse=True)  # monotone in the clearance level
            for L in levels:
                count, best = pile["levels"][str(L)][name]
                assert (best is None) == (count == 0)
                if name == "G" and best is not None:
                    assert best > 0  # {G} is robust, hence stable
        assert pile["levels"]["1"]["G"][0] <= sizes.eta * sizes.stereo_candidates
        assert pile["levels"]["1"]["N"][0] <= 12 * sizes.stereo_candidates
        assert pile["cycle_seconds"] > 0
    for L in levels:
        m = s["summary"][str(L)]
        n = np.array([p["levels"][str(L)]["N"][0] for p in s["piles"]], dtype=float)
        g = np.array([p["levels"][str(L)]["G"][0] for p in s["piles"]], dtype=float)
        assert m["mean_N"] == pytest.approx(n.mean()) and m["mean_G"] == pytest.approx(g.mean())
        assert m["std_N"] == pytest.approx(n.std(ddof=1)) and m["std_G"] == pytest.approx(g.std(ddof=1))
        # Appendix A's gamma fit with alpha = 2: sigma = mean / sqrt(2).
        assert m["sigma_gamma_N"] == pytest.approx(n.mean() / np.sqrt(2))
        assert m["sigma_gamma_G"] == pytest.approx(g.mean() / np.sqrt(2))
        assert m["percent_G_more"] == pytest.approx(100 * np.mean(g > n))
        assert m["percent_G_at_least"] == pytest.approx(100 * np.mean(g >= n))
    assert [o["number"] for o in s["observations"]] == [1, 2, 3, 4, 5]
    # Observation 2, recomputed: {G} finds more picks in most piles at every level.
    assert s["observations"][1]["holds"] == all(s["summary"][str(L)]["percent_G_more"] > 50 for L in levels)
    # Observation 3, recomputed: wherever both sets found a pick, {G}'s best is better.
    both = [
        (p["levels"][str(L)]["G"][1], p["levels"][str(L)]["N"][1])
        for p in s["piles"]
        for L in levels
        if p["levels"][str(L)]["G"][0] > 0 and p["levels"][str(L)]["N"][0] > 0
    ]
    assert s["observations"][2]["holds"] == all(qg > qn for qg, qn in both)
    assert s["observations"][4]["holds"]  # monotone by construction
    assert s["cycle_time"]["total"]["mean"] > 0
    assert len(s["noise"]) == len(sizes.noise)
    for entry in s["noise"]:
        for name in ("G", "N"):
            for L in levels:
                v = entry[name][str(L)]
                assert 0 <= v["mean_hit"] <= v["mean_clear"]
                assert 0 <= v["best_pick_hits"] <= v["piles_with_pick"] <= sizes.stereo_piles
    # Without noise the study plans on the same pile model as the main table: the same counts.
    exact = s["noise"][0]
    for L in levels:
        for name in ("N", "G"):
            mean = np.mean([p["levels"][str(L)][name][0] for p in s["piles"]])
            assert exact[name][str(L)]["mean_clear"] == pytest.approx(mean)


# --- the piles in parallel, resumable ------------------------------------------------------------------------------


def test_parallel_piles_are_the_sequential_ones_and_a_rerun_resumes(tmp_path):
    pytest.importorskip("mujoco")
    pytest.importorskip("coacd")
    from bestpick.experiments import piles

    part = bestpick.Mesh.load(str(bestpick.data_path("conrod/conrod.ply")))
    bin, parts, seeds = bestpick.Bin(), 3, [3, 4, 5]
    sequential, parallel = tmp_path / "sequential", tmp_path / "parallel"
    assert piles.simulate_piles(part, bin, seeds, parts, cache_dir=sequential, workers=1) == seeds
    assert sorted(piles.simulate_piles(part, bin, seeds, parts, cache_dir=parallel, workers=2)) == seeds
    for seed in seeds:  # the same piles, bit for bit, whatever the number of processes
        a = piles.simulated_pile(part, parts, seed, bin, sequential)
        b = piles.simulated_pile(part, parts, seed, bin, parallel)
        assert a[2] and b[2]  # both read from the cache now
        np.testing.assert_array_equal(a[0], b[0])
    # Interrupted: every finished pile is in the cache, one is not. The rerun drops only that one, the same pile.
    missing = next(parallel.glob(f"pile_{parts}_{seeds[1]}_*.npz"))
    missing.unlink()
    assert piles.simulate_piles(part, bin, seeds, parts, cache_dir=parallel, workers=2) == [seeds[1]]
    assert piles.simulate_piles(part, bin, seeds, parts, cache_dir=parallel, workers=2) == []
    np.testing.assert_array_equal(
        piles.simulated_pile(part, parts, seeds[1], bin, parallel)[0],
        piles.simulated_pile(part, parts, seeds[1], bin, sequential)[0],
    )
    # The experiments' loop yields them in seed order, all from the cache.
    yielded = list(piles.dropped_piles(part, bin, 3, parts, seeds[0], "test", parallel, workers=2))
    assert [row[0] for row in yielded] == seeds and all(row[3] for row in yielded)
    with pytest.raises(bestpick.InputError, match="workers"):
        piles.simulate_piles(part, bin, [99], parts, cache_dir=parallel, workers=0)


def test_parallel_piles_from_a_script_read_on_stdin(tmp_path):
    # A spawned worker re-imports the main module, which a script piped to `python -` does not have: the piles are
    # then dropped in the parent, one after the other, instead of the pool breaking.
    pytest.importorskip("mujoco")
    pytest.importorskip("coacd")
    script = (
        "import bestpick\n"
        "from bestpick.experiments import piles\n"
        "part = bestpick.Mesh.load(str(bestpick.data_path('conrod/conrod.ply')))\n"
        f"print(piles.simulate_piles(part, bestpick.Bin(), [1, 2], 1, cache_dir={str(tmp_path)!r}, workers=2))\n"
    )
    result = subprocess.run([sys.executable, "-"], input=script, capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "[1, 2]"


# --- the sweeps as Ray tasks ---------------------------------------------------------------------------------------

#: What may differ between two runs of the same experiment: the timings, whether a pile came from the cache, and
#: the run's own record (its command, engine, start time).
_RUN_DEPENDENT = {"run", "cached", "stages", "cycle_time"}


def _without_timings(value):
    if isinstance(value, dict):
        return {
            k: _without_timings(v)
            for k, v in value.items()
            if k not in _RUN_DEPENDENT and "seconds" not in k and not k.endswith("_ms")
        }
    if isinstance(value, list):
        return [_without_timings(v) for v in value]
    return value


def test_the_sweeps_on_ray_give_the_sequential_numbers(quick_run, tmp_path):
    """The quick run again with its piles from the same cache and every sweep (the μ funnel's grasp sets, the
    planning on each simulated and stereo pile) as a task of a local Ray instance of 2 CPUs, each worker on a
    context of its own at one thread: every number of summary.json but the timings is the sequential run's."""
    pytest.importorskip("ray")
    from bestpick.catalog import RayEngine

    out, sequential, _ = quick_run
    engine = RayEngine(num_cpus=2)
    try:
        on_ray = experiment.run(
            "all", tmp_path / "ray", quick=True, cache_dir=out.parent / "cache", engine=engine.start()
        )
    finally:
        engine.close()
    assert on_ray["run"]["cluster"] == "ray"
    assert all(p["cached"] for variant in ("ground", "bin") for p in on_ray["sim_piles"][variant]["piles"])
    assert _without_timings(json.loads(json.dumps(on_ray, default=experiment._json_default))) == _without_timings(
        sequential
    )
    # The figures the workers drew for the driver to write are there, under the same names.
    assert on_ray["figures"] == sequential["figures"]
    for name in on_ray["figures"]:
        assert (tmp_path / "ray" / name).stat().st_size > 1000
