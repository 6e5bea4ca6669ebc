"""Property-based fuzzing of configurations and inputs through the public API.

No exception escapes except the documented ones (ConfigError, DivergenceError), and each
ConfigError message names the offending field.
"""

import dataclasses
import math

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from auv_mujoco import AUVParams, ConfigError, ControllerGains, DivergenceError, Scenario, simulate
from auv_mujoco.config import config_from_dict
from auv_mujoco.fractional import GLStream, grunwald_letnikov

TABLES = {"vehicle": AUVParams, "controller": ControllerGains, "scenario": Scenario}
FIELDS = {t: [f.name for f in dataclasses.fields(c)] for t, c in TABLES.items()}

scalars = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True), st.integers(-10**6, 10**6),
    st.booleans(), st.text(max_size=8), st.none(),
    st.sampled_from(["rl", "caputo", "discrete", "continuous", "paper", "+", "free", "hold",
                     "sign", "sat", "circle"]),
)
values = st.one_of(scalars, st.lists(scalars, max_size=4),
                   st.dictionaries(st.sampled_from(["mass", "X_u", "bogus"]), scalars,
                                   max_size=2))


def key_for(table):
    names = FIELDS.get(table, ["mass"])
    typo = st.sampled_from(names).map(lambda s: s[:-1] + "x")
    return st.one_of(st.sampled_from(names), typo, st.text(min_size=1, max_size=6))


tables = st.sampled_from(["vehicle", "controller", "scenario", "vehicles", "gains"])
configs = tables.flatmap(lambda t: st.dictionaries(key_for(t), values, max_size=4)
                         .map(lambda d, t=t: (t, d)))
documents = st.lists(configs, max_size=3).map(dict)


def _assert_names_field(exc: ConfigError):
    assert exc.field and exc.field in str(exc)
    assert "expected" in str(exc)


@settings(max_examples=700, deadline=None, suppress_health_check=list(HealthCheck))
@given(documents)
def test_config_documents_fail_only_with_named_config_errors(doc):
    try:
        config = config_from_dict(doc)
    except ConfigError as exc:
        _assert_names_field(exc)
        return
    assert isinstance(config.params, AUVParams)


short = st.floats(1e-4, 0.02)
options = st.fixed_dictionaries({}, optional={
    "equivalent": st.sampled_from(["discrete", "continuous", "paper", "bogus"]),
    "surface": st.sampled_from(["rl", "caputo", 3]),
    "mu": st.one_of(st.floats(-1, 3), st.just(math.nan)),
    "alpha": st.floats(-5, 50),
    "K_s": st.lists(st.floats(-10, 5000), min_size=1, max_size=3),
    "saturation": st.one_of(st.none(), st.lists(st.floats(-1, 1e4), min_size=3, max_size=3)),
    "switching": st.sampled_from(["sign", "sat"]),
    "boundary_layer": st.floats(-1, 5),
    "memory_window": st.one_of(st.none(), st.integers(-2, 50)),
    "yaw": st.sampled_from(["free", "hold", "x"]),
    "plant_perturbation": st.dictionaries(st.sampled_from(["mass", "X_u", "nope"]),
                                          st.floats(-2, 2), max_size=2),
    "eta0": st.lists(st.floats(-1e5, 1e5), min_size=2, max_size=4),
})


@settings(max_examples=400, deadline=None, suppress_health_check=list(HealthCheck))
@given(st.sampled_from(["fsmc", "hybrid", "pd", "lqr"]), st.floats(-0.01, 0.05), short,
       st.integers(-2, 2**40), st.floats(-1, 1e4), options)
def test_simulate_fails_only_with_documented_errors(controller, duration, dt, seed, sigma, opts):
    try:
        result = simulate(controller, duration=duration, dt=dt, seed=seed, noise_std=sigma,
                          **opts)
    except ConfigError as exc:
        _assert_names_field(exc)
        return
    except DivergenceError as exc:
        assert exc.variable in str(exc) and f"step {exc.step}" in str(exc)
        return
    assert np.all(np.isfinite(result.eta)) and result.t.shape[0] == result.eta.shape[0]


@settings(max_examples=100, deadline=None)
@given(st.lists(st.floats(-1e6, 1e6), min_size=1, max_size=300), st.floats(0.05, 1.95),
       st.floats(1e-4, 1.0))
def test_gl_stream_and_batch_agree_on_arbitrary_signals(x, mu, h):
    batch = grunwald_letnikov(x, mu, h)
    stream = GLStream(mu, h, capacity=3)
    out = np.array([stream.push(v)[0] for v in x])
    scale = max(1.0, float(np.max(np.abs(batch))))
    assert np.max(np.abs(out - batch)) <= 1e-9 * scale


CLI_OPTIONS = ["--controller", "--engine", "--duration", "--dt", "--seed", "--noise",
               "--noise-run", "--fluid", "--workers", "--width", "--height", "--fps",
               "--speed", "--camera", "--render-workers", "--bogus"]
cli_values = st.one_of(st.sampled_from(["hybrid", "fsmc,pd", "analytic", "mujoco", "lqr", "",
                                        "none", "track", "-1", "0", "1e-3", "nan", "inf",
                                        "1e9", "abc", "3", "7"]),
                       st.floats(allow_nan=True).map(str), st.integers(-5, 5000).map(str))
argvs = st.lists(st.tuples(st.sampled_from(CLI_OPTIONS), cli_values), max_size=4).map(
    lambda pairs: [tok for pair in pairs for tok in pair])


@settings(max_examples=300, deadline=None, suppress_health_check=list(HealthCheck))
@given(argvs)
def test_cli_options_fail_only_with_one_line_naming_the_option(tmp_path_factory, argv):
    import contextlib
    import io

    from auv_mujoco import run as run_module
    from auv_mujoco.run import job as job_module

    out = tmp_path_factory.mktemp("cli")
    err = io.StringIO()
    ran = []
    original = job_module.run_job
    run_module.run_job = ran.append  # validation is what is fuzzed, not the whole study
    try:
        with contextlib.redirect_stderr(err):
            status = run_module.main([*argv, "--no-video", "--out", str(out)])
    finally:
        run_module.run_job = original
    text = err.getvalue().strip()
    if status == 0:
        assert len(ran) == 1 and not text
        return
    assert status == 2, text
    last = text.splitlines()[-1]  # argparse prints its usage line first
    assert last.startswith(("error:", "usage:")) or ": error: " in last
    named = [opt for opt in CLI_OPTIONS if opt in last] or ["unrecognized arguments"]
    assert any(n in last for n in named), last


VIDEO_OPTIONS = ["--width", "--height", "--fps", "--speed", "--render-workers", "--duration",
                 "--dt", "--camera"]
video_values = st.one_of(
    st.sampled_from(["16", "15", "64", "641", "8192", "8200", "16384", "16386", "100000",
                     "1e-9", "0.03", "0.5", "10", "240", "241", "1000000", "0", "-2",
                     "nan", "inf", "abc", "track", "drone", "1", "2", "0.3", "257"]),
    st.integers(-10, 20000).map(str), st.floats(1e-12, 1e6).map(repr))
video_argvs = st.lists(st.tuples(st.sampled_from(VIDEO_OPTIONS), video_values),
                       max_size=4).map(lambda pairs: [tok for pair in pairs for tok in pair])


@settings(max_examples=150, deadline=None, suppress_health_check=list(HealthCheck))
@given(video_argvs, st.booleans(), st.booleans())
def test_prepare_checks_video_options_with_one_line(tmp_path_factory, argv, pair, conflict):
    """The real checks phase (``prepare``), videos on: a bad value is exit 2 and one line
    naming its option; a good one is a prepared job. Nothing is simulated: ``run_job``
    only records the job."""
    import contextlib
    import io

    from auv_mujoco import run as run_module

    out = tmp_path_factory.mktemp("video") / "out"
    extra = ["--controller", "fsmc,hybrid" if pair else "hybrid"]
    extra += ["--video-each", "--no-video"] if conflict else []
    err, jobs = io.StringIO(), []
    original = run_module.run_job
    run_module.run_job = jobs.append
    try:
        with contextlib.redirect_stderr(err):
            status = run_module.main([*argv, *extra, "--out", str(out)])
    finally:
        run_module.run_job = original
    text = err.getvalue()
    if status == 0:
        assert not text and len(jobs) == 1 and jobs[0].render is not None
        job = jobs[0]
        run = job.configs[0]
        n_steps = Scenario(duration=run.duration, dt=run.dt).n_steps
        panes = 2 if pair else 1
        assert job.render.width * panes <= 16384 and job.render.height <= 16384
        assert job.render.width * panes * job.render.height <= 139264 * 256
        assert n_steps * run.dt / job.render.speed * job.render.fps < 100_000
        return
    assert status == 2, text
    assert text.count("\n") == 1 and text.startswith("error: ") and "Traceback" not in text
    named = [o for o in [*VIDEO_OPTIONS, "--video-each"] if o in text]
    assert named, text
    assert not out.exists() or not [p for p in out.iterdir() if p.is_dir()]
