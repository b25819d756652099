"""The Pythonic API on its own: the model object (JSON round trip, repr,
compensation against eq. (17) written out), simulation truth, noise
parameters against a known curve, input types."""
import json
import threading

import numpy as np
import pytest

import resotherm


@pytest.fixture(scope="module")
def sim():
    return resotherm.simulate("paper-chamber", seed=5)


@pytest.fixture(scope="module")
def model(sim):
    return resotherm.calibrate(time_s=sim["time_s"], freq_hz=sim["freq_hz"], rate=sim["rate_dph"],
                               chamber_temp_c=sim["chamber_temp_c"])


def test_model_recovers_the_simulators_thermometer(model):
    # The simulated gyro: k = 0.0536 Hz/°C, f0 = 3837.4714 Hz (seed paper eq. (18)),
    # against the chamber's plateau temperatures (0.2 % low here: the resonator
    # does not quite reach the chamber's temperature on each plateau).
    assert model.k_hz_per_c == pytest.approx(0.0536, rel=5e-3)
    assert model.f0_hz == pytest.approx(3837.4714, abs=0.05)
    assert model.thermometer_kind == "frequency"
    assert model.rate_unit == "°/h"
    assert len(model.coefficients) == model.bias_order + 1
    q = model.quality
    assert q["thermometer_r_squared"] > 0.999 and q["bias_r_squared"] > 0.99


def test_rate_unit_is_the_models_text_through_json(sim):
    # rate_unit= in any spelling is written as its symbol; a column without a
    # unit in its name is described; either survives MODEL.json.
    data = {"time_s": sim["time_s"], "freq_hz": sim["freq_hz"], "rate_comp": sim["rate_dph"],
            "chamber_temp_c": sim["chamber_temp_c"]}
    given = resotherm.calibrate(data, rate_col="rate_comp", rate_unit="deg/h")
    plain = resotherm.calibrate(data, rate_col="rate_comp")
    assert given.rate_unit == "°/h"
    assert plain.rate_unit == "unit of column 'rate_comp'"
    for m in (given, plain):
        assert resotherm.Model.from_json(m.to_json()).rate_unit == m.rate_unit
        assert json.loads(m.to_json())["units"]["rate"] == m.rate_unit


def test_repr_shows_k_f0_coefficients_and_quality(model):
    r = repr(model)
    assert r.startswith("<resotherm.Model frequency thermometer: k = ")
    for needle in ("Hz/°C", "f0 = ", "bias coefficients [", "R² ", "residual SD"):
        assert needle in r
    assert f"{model.coefficients[0]!r}"[:8] in r


def test_json_round_trip_is_exact(model):
    text = model.to_json()
    doc = json.loads(text)
    assert doc["format_version"] == 2 if "format_version" in doc else True
    again = resotherm.Model.from_json(text)
    assert again.to_json() == text
    assert again.k_hz_per_c == model.k_hz_per_c
    np.testing.assert_array_equal(again.coefficients, model.coefficients)
    with pytest.raises(ValueError):
        resotherm.Model.from_json('{"not": "a model"}')


def test_compensate_is_eq_17_vectorised(model, sim):
    f, s = sim["freq_hz"][:5000], sim["rate_dph"][:5000]
    out = model.compensate(f, s)
    t_hat = (f - model.f0_hz) / model.k_hz_per_c  # eq. (16)
    q = np.polynomial.polynomial.polyval(t_hat, model.coefficients)
    np.testing.assert_allclose(out, s - q, rtol=1e-12, atol=1e-9)  # eq. (17), no scale factor or rate term
    np.testing.assert_allclose(model.temperature_c(f), t_hat, rtol=1e-15)
    # Lists and float32 are accepted; the result does not depend on the layout.
    np.testing.assert_array_equal(model.compensate(list(f), list(s)), out)
    np.testing.assert_array_equal(model.compensate(np.repeat(f, 2)[::2], np.repeat(s, 2)[::2]), out)
    assert model.compensate(f.astype(np.float32), s.astype(np.float32)).dtype == np.float64
    with pytest.raises(ValueError, match="same length"):
        model.compensate(f, s[:-1])


def test_compensate_runs_in_threads(model, sim):
    f, s = sim["freq_hz"], sim["rate_dph"]
    want = model.compensate(f, s)
    results = [None] * 4

    def work(i):
        results[i] = model.compensate(f, s)

    threads = [threading.Thread(target=work, args=(i,)) for i in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for r in results:
        np.testing.assert_array_equal(r, want)


def test_compensation_removes_the_simulated_drift(model):
    run = resotherm.simulate("ambient-swing", seed=9)
    before = resotherm.stability(run["rate_dph"], rate_hz=10.0, tau_s=100.0)["stability"]
    comp = model.compensate(run["freq_hz"], run["rate_dph"], time_s=run["time_s"])
    after = resotherm.stability(comp, rate_hz=10.0, tau_s=100.0)["stability"]
    assert after < 0.2 * before


def test_noise_parameters_of_a_pure_white_noise_record():
    # White rate noise of σ per sample at 100 Hz: N = σ·√τ0 (IEEE 952 Annex C).
    sigma, rate_hz = 2.0, 100.0
    y = np.random.default_rng(3).normal(scale=sigma, size=400_000)
    p = resotherm.noise_parameters(y, rate_hz=rate_hz, unit="dph")
    arw = p["angle_random_walk_u_rts"]
    assert arw["found"]
    assert arw["value"] == pytest.approx(sigma / np.sqrt(rate_hz), rel=0.03)
    assert p["angle_random_walk_deg_per_rth"]["value"] == pytest.approx(arw["value"] / 60, rel=1e-12)
    # The slope-line reading under the key `resotherm adev --json` gives it.
    assert "line_value" not in arw
    assert arw["slope_line_value"] == pytest.approx(sigma / np.sqrt(rate_hz), rel=0.03)
    d = resotherm.deviation(y, rate_hz=rate_hz, stat="oadev", taus="dense")
    assert resotherm.noise_parameters(deviation=d)["angle_random_walk_u_rts"]["value"] == arw["value"]


def test_deviation_object(sim):
    d = resotherm.deviation(sim["rate_dph"], rate_hz=10.0, stat="mdev", taus="decade", unit="dph")
    assert d.stat == "mdev" and "modified" in d.statistic
    n = len(d.tau_s)
    for a in (d.m, d.n_terms, d.deviation, d.alpha, d.edf, d.ci_low, d.ci_high):
        assert len(a) == n
    assert np.all(d.ci_low < d.deviation) and np.all(d.deviation < d.ci_high)
    assert len(d.noise_type) == n
    assert "modified Allan deviation" in str(d)
    assert "mdev" in repr(d)


def test_statistics_and_scenarios_are_listed():
    names = [s["name"] for s in resotherm.statistics()]
    assert {"adev", "oadev", "mdev", "hdev", "tdev"} <= set(names)
    assert "paper-chamber" in resotherm.scenarios()
    with pytest.raises(ValueError, match="unknown scenario"):
        resotherm.simulate("no-such-scenario")


def test_report_names_its_arguments_not_the_commands_options(model, tmp_path):
    # The command says "--model is required (or --db for a fleet report)"
    # (tests/app/report_command_test.cpp); report() has no db.
    with pytest.raises(ValueError, match=r"^report: model is required$"):
        resotherm.report(str(tmp_path / "r"), chamber=str(tmp_path / "chamber.csv"))
    with pytest.raises(ValueError, match=r"^report: give chamber, run or both \(with model\)$"):
        resotherm.report(str(tmp_path / "r"), model=str(tmp_path / "MODEL.json"))
    with pytest.raises(ValueError, match=r"^report: out_dir is an empty folder name$"):
        resotherm.report("", model=model, chamber=str(tmp_path / "chamber.csv"))
    assert not (tmp_path / "r").exists()


def test_report_writes_the_html(model, tmp_path, sim):
    import shutil
    if shutil.which("gnuplot") is None:
        pytest.skip("gnuplot is not installed")
    from conftest import write_csv
    run = resotherm.simulate("paper-static", seed=2, duration_s=1200)
    write_csv(tmp_path / "run.csv", run)
    out = resotherm.report(str(tmp_path / "report"), model=model, run=str(tmp_path / "run.csv"))
    assert out["figures"] > 0 and out["run_samples"] == len(run["time_s"])
    assert (tmp_path / "report" / "index.html").exists()
