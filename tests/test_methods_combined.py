import numpy as np
import pytest
from hypothesis import assume, given

import ftjam
from conftest import failure_cases
from ftjam.methods import best_single_method, paper_method, robust_method, weighted_method
from ftjam.study import failure_cases as study_cases
from ftjam.study import sample_poses

# -- the methods -----------------------------------------------------------------------------


def _paper_axis(B, d, weighted=False):
    """Eqs. (13)-(18) written out once more in plain NumPy, from the paper's text."""
    S = B / np.linalg.norm(B, axis=1, keepdims=True)  # eq. (11): s_k = B_k / |B_k|
    G = np.abs(B @ S.T) / d[:, None]  # eq. (15): G[g, k] = f_g(s_k)
    with np.errstate(divide="ignore"):  # a zero ratio: log -inf
        log_w = np.log(G).sum(axis=0)  # eq. (16), in log space
    Sw = S.T * np.exp(log_w - log_w.max())  # eq. (17), scaled by the largest weight
    U, sigma, _ = np.linalg.svd(Sw)
    u1 = U[:, 0]  # eq. (17): first left singular vector
    aligned = S * np.sign(S @ u1)[:, None]  # eq. (18): every s_k on the side of u1
    total = aligned.T @ (np.exp(log_w - log_w.max()) if weighted else np.ones(len(d)))
    # how well the answer is determined: the gap after sigma_1, the sides of u1, the sum
    sigma = np.append(sigma, 0.0)
    margin = min((sigma[0] - sigma[1]) / sigma[0], np.abs(S @ u1).min(), np.linalg.norm(total))
    return total / np.linalg.norm(total), log_w, margin


def _log_w_at(B, d, s):
    return float(np.sum(np.log(np.abs(B @ s) / d)))


@given(failure_cases(min_K=2, max_K=30))
def test_the_paper_variants_follow_eqs_13_to_18(case):
    B, d = case
    assume(not ftjam.combine(B, d).degenerate)  # a tie: the paper's rule leaves the sense open
    _, log_w, margin = _paper_axis(B, d)
    # away from a tie, so that rounding cannot choose between two answers
    assume(margin > 1e-3 and _paper_axis(B, d, True)[2] > 1e-3)
    # and away from the library's zero rule (a ratio with |cos| <= TOL counts as zero), which
    # tests/test_combination_*.py check on their own
    cos = np.abs(B @ B.T) / np.outer(np.linalg.norm(B, axis=1), np.linalg.norm(B, axis=1))
    assume(np.all((cos == 0) | (cos > 1e-6)))
    for method, weighted in ((paper_method, False), (weighted_method, True)):
        r = method(B, d)
        want, _, _ = _paper_axis(B, d, weighted)
        assert min(np.abs(r.axis - want).max(), np.abs(r.axis + want).max()) < 1e-9
        assert r.log_w == pytest.approx(_log_w_at(B, d, want), rel=1e-9)
        assert r.min_f == pytest.approx(np.min(np.abs(B @ want) / d), rel=1e-9)
    # the best single axis: an s_k of largest weight (ties allowed), by brute force over k
    best = best_single_method(B, d)
    S = B / np.linalg.norm(B, axis=1, keepdims=True)
    top = [k for k in range(len(d)) if log_w[k] >= log_w.max() - 1e-9 * max(1.0, abs(log_w.max()))]
    assert any(
        min(np.abs(best.axis - S[k]).max(), np.abs(best.axis + S[k]).max()) < 1e-12 for k in top
    )
    assert best.log_w == pytest.approx(log_w.max(), rel=1e-9)


def test_the_simple_methods_take_the_exact_pruned_path():
    model = ftjam.example_manipulator()
    cases = study_cases(model, sample_poses(1500, seed=4, model=model), 0)
    B, d = cases.B, cases.d
    chunk = {"chunk_entries": 4 * cases.K}
    for method, weighted in ((paper_method, False), (weighted_method, True)):
        r = method(B, d)
        full = ftjam.combine(B, d, weighted=weighted, guarantee=False, method="full", **chunk)
        np.testing.assert_allclose(r.axis, full.paper_s_opt, rtol=0, atol=1e-12)
        assert r.details["kept"] < cases.K / 10
    r = robust_method(B, d)
    np.testing.assert_allclose(
        r.axis, ftjam.combine(B, d, method="full", **chunk).s_opt, atol=1e-12
    )
    assert r.details["kept"] < cases.K / 10
    best = best_single_method(B, d)
    full_log_w = ftjam.log_weights(B, d, **chunk)
    k = best.details["k"]
    assert k == int(np.argmax(full_log_w)) and best.details["kept"] < cases.K / 10
    np.testing.assert_allclose(abs(best.axis @ B[k]), np.linalg.norm(B[k]), rtol=1e-15)
