"""Step kinds (granlab.driver.steps): every kind of the schema has a driver, and each kind's
restriction, solved with a linear elastic tangent, gives the increment its name promises
(closed forms of isotropic elasticity)."""

import typing

import numpy as np
import pytest

from granlab import config as C
from granlab.driver.steps import DRIFT_TOL, KINDS, Context, kind_of

NUM = C.NumericsConfig()
E, NU = 50e3, 0.25  # kPa, -
LAM, MU = E * NU / ((1 + NU) * (1 - 2 * NU)), E / (2 * (1 + NU))
D_EL = np.zeros((6, 6))
D_EL[:3, :3] = LAM
D_EL[range(6), range(6)] += np.array([2 * MU] * 3 + [MU] * 3)  # tensor shear strains: d tau = 2 mu d eps_ij
UNTIL = {"eps_a": 0.1}


def schema_kinds():
    """The step classes of the schema's discriminated union."""
    union = typing.get_args(C.Step)[0]
    return set(typing.get_args(union))


def test_every_schema_kind_has_a_driver():
    assert schema_kinds() == set(KINDS)


def solve(step, sigma=(100.0, 100.0, 100.0, 0, 0, 0), h=1e-3):
    ctx = Context(sigma=np.array(sigma, float), eps=np.zeros(6), e=0.7)
    kind = kind_of(step, NUM)
    kind.start(ctx)
    r = kind.restriction(ctx, h)
    deps = np.linalg.solve(r.M @ D_EL + r.N, r.b)
    return deps, D_EL @ deps


def test_drained_triaxial_keeps_the_lateral_stress():
    deps, dsig = solve(C.TriaxialStep(kind="triaxial", until=UNTIL))
    assert deps[0] == pytest.approx(1e-3)
    assert np.allclose(dsig[1:], 0, atol=1e-9)
    assert deps[1] == pytest.approx(-NU * 1e-3)  # Poisson's ratio of the elastic solid
    assert dsig[0] == pytest.approx(E * 1e-3)


def test_extension_and_constant_p():
    deps, _ = solve(C.TriaxialStep(kind="triaxial", direction="extension", until={"eps_a": -0.1}))
    assert deps[0] == pytest.approx(-1e-3)
    deps, dsig = solve(C.TriaxialStep(kind="triaxial", lateral="p", until=UNTIL))
    assert dsig[:3].sum() == pytest.approx(0, abs=1e-9)
    assert dsig[1] == pytest.approx(dsig[2])
    assert np.allclose(dsig[3:], 0, atol=1e-9)


def test_undrained_triaxial_is_isochoric():
    deps, dsig = solve(C.TriaxialStep(kind="triaxial", drainage="undrained", until=UNTIL))
    assert deps[:3].sum() == pytest.approx(0, abs=1e-15)
    assert deps[1] == pytest.approx(-0.5e-3)
    assert dsig[1] == pytest.approx(dsig[2])
    # elastic, isochoric: dq = d sigma_1 - d sigma_3 = 2 mu (d eps_1 - d eps_3) = 2 mu (3/2) d eps_a
    assert dsig[0] - dsig[2] == pytest.approx(2 * MU * 1.5e-3)


@pytest.mark.parametrize("b", [0.0, 0.5, 1.0])
def test_true_triaxial_keeps_p_and_b(b):
    sigma = (150.0, 100.0 + 50.0 * b, 100.0, 0, 0, 0)  # b of the start state
    deps, dsig = solve(C.TrueTriaxialStep(kind="true_triaxial", b=b, until=UNTIL), sigma=sigma)
    assert deps[0] == pytest.approx(1e-3)
    assert dsig[:3].sum() == pytest.approx(0, abs=1e-9)
    s = np.array(sigma[:3]) + dsig[:3]
    assert (s[1] - s[2]) / (s[0] - s[2]) == pytest.approx(b, abs=1e-12)


def test_oedometric_has_no_lateral_strain():
    deps, dsig = solve(C.OedometricStep(kind="oedometric", until=UNTIL))
    assert np.allclose(deps[1:], 0, atol=1e-15)
    assert dsig[1] / dsig[0] == pytest.approx(NU / (1 - NU))  # K0 of the elastic solid


def test_isotropic_increment_of_mean_stress():
    step = C.IsotropicStep(kind="isotropic", p_kPa=200.0)
    kind = kind_of(step, NUM)
    assert kind.nominal_increment() == NUM.d_p_kPa
    deps, dsig = solve(step, h=10.0)
    assert np.allclose(dsig, [10, 10, 10, 0, 0, 0], atol=1e-9)
    assert np.allclose(deps[:3], 10.0 / (3 * LAM + 2 * MU))
    # the last increment is cut to what is left and ends the step
    assert kind.clip(10.0, None, {"p_kPa": 195.0}) == (5.0, True)


def test_general_step_ramps_each_component():
    targets = {"eps_11": 0.01, "sig_22_kPa": 120.0, "sig_33_kPa": 100.0, "sig_23_kPa": 0.0, "sig_13_kPa": 0.0,
               "eps_12": 0.002}
    step = C.GeneralStep(kind="general", targets=targets, increments=10)
    kind = kind_of(step, NUM)
    assert not kind.adaptive() and kind.nominal_increment() == pytest.approx(0.1)
    deps, dsig = solve(step, h=0.1)
    assert deps[0] == pytest.approx(1e-3) and deps[5] == pytest.approx(2e-4)
    assert dsig[1] == pytest.approx(2.0) and dsig[2] == pytest.approx(0, abs=1e-9)


def test_cyclic_reverses_at_the_amplitude():
    step = C.CyclicTriaxialStep(kind="cyclic_triaxial", amplitude_q_kPa=30.0, until={"cycles": 2})
    ctx = Context(sigma=np.array([100.0, 100, 100, 0, 0, 0]), eps=np.zeros(6), e=0.7)
    kind = kind_of(step, NUM)
    kind.start(ctx)
    assert kind.restriction(ctx, 1e-3).b[0] == pytest.approx(1e-3)
    assert kind.reversal({"q_kPa": 29.0}, ctx) is None
    assert kind.reversal({"q_kPa": 30.5}, ctx) == ("reverse", "q_kPa", 30.0)
    kind.reverse(ctx, 0.004)
    assert ctx.cyc_sign == -1.0 and ctx.reversals == 1
    assert kind.restriction(ctx, 1e-3).b[0] == pytest.approx(-1e-3)
    assert kind.reversal({"q_kPa": -30.5}, ctx) == ("reverse", "q_kPa", -30.0)


def test_round_off_drift_is_left_alone_and_a_real_drift_corrected():
    step = C.TriaxialStep(kind="triaxial", until=UNTIL)
    kind = kind_of(step, NUM)
    ctx = Context(sigma=np.array([100.0, 100.0, 100.0, 0, 0, 0]), eps=np.zeros(6), e=0.7)
    kind.start(ctx)
    small = 0.5 * DRIFT_TOL * 100.0
    ctx.sigma = np.array([150.0, 100.0 + small, 100.0 - 1e-3, 0, 0, 0])
    b = kind.restriction(ctx, 1e-3).b
    assert b[1] == 0.0  # round-off: left alone
    assert b[2] == pytest.approx(1e-3)  # a drift of 1e-3 kPa is corrected back to sigma_r0
