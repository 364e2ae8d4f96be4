"""Schedules and samplers of olsd_ros.diffusion, checked against diffusers' schedulers (test-only oracle)."""

import math

import pytest
import torch

from olsd_ros.diffusion import (
    PREDICTION_TYPES,
    NoiseSchedule,
    RePaint,
    ddim_step,
    ddim_timesteps,
    ddpm_step,
    masked_sample,
    repaint_levels,
    sample,
)

diffusers = pytest.importorskip("diffusers", reason="diffusers is the test oracle; install the package's test extras")
DIFFUSERS_SCHEDULE = {"linear": "linear", "scaled_linear": "scaled_linear", "cosine": "squaredcos_cap_v2"}


def oracle(cls: type, schedule: str = "linear", num_train: int = 1000, **kwargs):
    return cls(num_train_timesteps=num_train, beta_schedule=DIFFUSERS_SCHEDULE[schedule], clip_sample=False, **kwargs)


def toy_model(x: torch.Tensor, t: int) -> torch.Tensor:
    """A smooth deterministic stand-in for a network: output shaped like x, depending on x and t."""
    return 0.4 * torch.tanh(x) + 0.1 * math.sin(t / 37.0)


@pytest.mark.parametrize("schedule", ["linear", "scaled_linear", "cosine"])
@pytest.mark.parametrize("num_train", [1000, 100])
def test_alphas_cumprod_match_diffusers(schedule, num_train):
    ours = NoiseSchedule(num_train, schedule, beta_start=0.00085, beta_end=0.012)
    ref = oracle(diffusers.DDPMScheduler, schedule, num_train, beta_start=0.00085, beta_end=0.012)
    torch.testing.assert_close(ours.betas, ref.betas, atol=1e-6, rtol=1e-5)
    torch.testing.assert_close(ours.alphas_cumprod, ref.alphas_cumprod, atol=1e-6, rtol=1e-5)


@pytest.mark.parametrize("spacing", ["leading", "trailing", "linspace"])
@pytest.mark.parametrize("steps", [1, 3, 7, 10, 20, 50, 1000])
def test_ddim_timesteps_match_diffusers(spacing, steps):
    ref = oracle(diffusers.DDIMScheduler, timestep_spacing=spacing)
    ref.set_timesteps(steps)
    assert torch.equal(ddim_timesteps(1000, steps, spacing), ref.timesteps)


def test_ddim_timesteps_rejects_bad_counts():
    with pytest.raises(ValueError, match="num_steps"):
        ddim_timesteps(100, 0)
    with pytest.raises(ValueError, match="spacing"):
        ddim_timesteps(100, 10, "middle")


def test_q_sample_and_velocity_match_diffusers():
    ours, ref = NoiseSchedule(1000, "cosine"), oracle(diffusers.DDPMScheduler, "cosine")
    g = torch.Generator().manual_seed(0)
    x0, noise = torch.randn(5, 2, 4, 4, 3, generator=g), torch.randn(5, 2, 4, 4, 3, generator=g)
    t = torch.tensor([0, 10, 500, 900, 999])
    torch.testing.assert_close(ours.q_sample(x0, t, noise), ref.add_noise(x0, noise, t))
    torch.testing.assert_close(ours.target(x0, noise, t, "v_prediction"), ref.get_velocity(x0, noise, t))
    assert torch.equal(ours.target(x0, noise, t, "epsilon"), noise)
    assert torch.equal(ours.target(x0, noise, t, "sample"), x0)


def test_snr_matches_diffusers():
    from diffusers.training_utils import compute_snr

    ours, ref = NoiseSchedule(1000, "scaled_linear"), oracle(diffusers.DDPMScheduler, "scaled_linear")
    t = torch.tensor([0, 1, 250, 999])
    torch.testing.assert_close(ours.snr(t), compute_snr(ref, t), rtol=1e-4, atol=1e-6)


@pytest.mark.parametrize("prediction_type", PREDICTION_TYPES)
def test_prediction_conversions_round_trip(prediction_type):
    s = NoiseSchedule(1000, "linear")
    g = torch.Generator().manual_seed(1)
    x0, noise = torch.randn(3, 7, generator=g), torch.randn(3, 7, generator=g)
    t = torch.tensor([3, 400, 990])
    x_t = s.q_sample(x0, t, noise)
    x0_hat, eps_hat = s.split(s.target(x0, noise, t, prediction_type), x_t, t, prediction_type)
    torch.testing.assert_close(x0_hat, x0, atol=2e-3, rtol=1e-3)  # x0 from eps divides by sqrt(ab) ~ 0.006 at t=990
    torch.testing.assert_close(eps_hat, noise, atol=1e-4, rtol=1e-4)


@pytest.mark.parametrize("prediction_type", PREDICTION_TYPES)
@pytest.mark.parametrize("eta", [0.0, 0.6])
@pytest.mark.parametrize(("spacing", "steps"), [("leading", 10), ("trailing", 20), ("leading", 7)])
@pytest.mark.parametrize("clip", [None, 1.0])
def test_ddim_step_matches_diffusers(prediction_type, eta, spacing, steps, clip):
    schedule = NoiseSchedule(1000, "scaled_linear", beta_start=0.00085, beta_end=0.012)
    ref = diffusers.DDIMScheduler(num_train_timesteps=1000, beta_schedule="scaled_linear", beta_start=0.00085,
                                  beta_end=0.012, prediction_type=prediction_type, clip_sample=clip is not None,
                                  clip_sample_range=clip or 1.0, timestep_spacing=spacing)
    ref.set_timesteps(steps)
    g = torch.Generator().manual_seed(2)
    for t in ref.timesteps[[0, len(ref.timesteps) // 2, -1]].tolist():
        x_t, out, noise = (torch.randn(2, 1, 4, 4, 2, generator=g) for _ in range(3))
        expected = ref.step(out, t, x_t, eta=eta, variance_noise=noise if eta else None)
        x_prev, x0 = ddim_step(out, t, t - 1000 // steps, x_t, schedule, prediction_type, eta, clip=clip, noise=noise)
        torch.testing.assert_close(x_prev, expected.prev_sample, atol=1e-5, rtol=1e-4)
        torch.testing.assert_close(x0, expected.pred_original_sample, atol=1e-5, rtol=1e-4)


@pytest.mark.parametrize("set_alpha_to_one", [True, False])
def test_ddim_final_step_alpha(set_alpha_to_one):
    schedule = NoiseSchedule(1000, set_alpha_to_one=set_alpha_to_one)
    ref = oracle(diffusers.DDIMScheduler, set_alpha_to_one=set_alpha_to_one)
    ref.set_timesteps(10)
    g = torch.Generator().manual_seed(3)
    x_t, out = torch.randn(4, 3, generator=g), torch.randn(4, 3, generator=g)
    x_prev, _ = ddim_step(out, 0, -100, x_t, schedule)
    torch.testing.assert_close(x_prev, ref.step(out, 0, x_t).prev_sample)


@pytest.mark.parametrize("prediction_type", PREDICTION_TYPES)
@pytest.mark.parametrize("steps", [1000, 25])
def test_ddpm_step_matches_diffusers(prediction_type, steps):
    schedule = NoiseSchedule(1000, "linear")
    ref = oracle(diffusers.DDPMScheduler, prediction_type=prediction_type)
    ref.set_timesteps(steps)
    timesteps = ref.timesteps.tolist()
    for i in [0, len(timesteps) // 2, len(timesteps) - 1]:
        t, t_prev = timesteps[i], (timesteps[i + 1] if i + 1 < len(timesteps) else -1)
        g = torch.Generator().manual_seed(10 + i)
        x_t, out = torch.randn(2, 3, 5, generator=g), torch.randn(2, 3, 5, generator=g)
        expected = ref.step(out, t, x_t, generator=torch.Generator().manual_seed(i))
        x_prev, x0 = ddpm_step(out, t, t_prev, x_t, schedule, prediction_type, torch.Generator().manual_seed(i))
        torch.testing.assert_close(x_prev, expected.prev_sample, atol=1e-5, rtol=1e-4)
        torch.testing.assert_close(x0, expected.pred_original_sample, atol=1e-5, rtol=1e-4)


@pytest.mark.parametrize("spacing", ["leading", "trailing"])
@pytest.mark.parametrize("eta", [0.0, 1.0])
def test_ddim_sampling_loop_matches_diffusers(spacing, eta):
    schedule = NoiseSchedule(1000, "linear")
    ref = oracle(diffusers.DDIMScheduler, timestep_spacing=spacing)
    ref.set_timesteps(20)
    g = torch.Generator().manual_seed(4)
    x = torch.randn(2, 1, 4, 4, 2, generator=g)
    for t in ref.timesteps.tolist():
        x = ref.step(toy_model(x, t), t, x, eta=eta, generator=g).prev_sample
    ours = sample(toy_model, (2, 1, 4, 4, 2), schedule, 20, eta=eta, spacing=spacing,
                  generator=torch.Generator().manual_seed(4))
    torch.testing.assert_close(ours, x, atol=1e-5, rtol=1e-4)


# ---- masked sampler --------------------------------------------------------------------------------

def reference_and_mask(shape=(2, 1, 6, 6, 4), seed=5):
    g = torch.Generator().manual_seed(seed)
    x_ref = torch.where(torch.rand(shape, generator=g) < 0.3, 1.0, -1.0)
    mask = (torch.rand(shape, generator=g) < 0.5).float()
    return x_ref, mask


@pytest.mark.parametrize("method", ["ddim", "ddpm"])
@pytest.mark.parametrize("repaint", [None, RePaint(2, 3)])
def test_masked_region_equals_reference_exactly(method, repaint):
    schedule = NoiseSchedule(1000, "cosine")
    x_ref, mask = reference_and_mask()
    out = masked_sample(toy_model, x_ref, mask, schedule, 8, method=method, repaint=repaint,
                        generator=torch.Generator().manual_seed(0))
    known = mask.bool()
    assert torch.equal(out[known], x_ref[known])
    assert not torch.equal(out[~known], x_ref[~known])


def test_all_ones_mask_returns_reference():
    x_ref, _ = reference_and_mask()
    out = masked_sample(toy_model, x_ref, torch.ones(1, 1, 1, 1, 1), NoiseSchedule(100), 5,
                        generator=torch.Generator().manual_seed(0))
    assert torch.equal(out, x_ref)


@pytest.mark.parametrize(("method", "eta"), [("ddim", 0.0), ("ddim", 0.8), ("ddpm", 0.0)])
def test_zero_mask_equals_unconditional(method, eta):
    schedule = NoiseSchedule(1000)
    x_ref, mask = reference_and_mask()
    out = masked_sample(toy_model, x_ref, torch.zeros_like(mask), schedule, 10, method=method, eta=eta,
                        generator=torch.Generator().manual_seed(7))
    free = sample(toy_model, x_ref.shape, schedule, 10, method=method, eta=eta,
                  generator=torch.Generator().manual_seed(7))
    assert torch.equal(out, free)


def test_graph_features_with_broadcast_mask_and_batch_shape():
    x_ref = torch.randn(50, 4, generator=torch.Generator().manual_seed(1))
    mask = (torch.arange(50) % 3 == 0).float()[:, None]  # [N, 1] broadcast over the C channels
    out = masked_sample(toy_model, x_ref, mask, NoiseSchedule(1000), 6, generator=torch.Generator().manual_seed(2))
    assert out.shape == (50, 4) and torch.equal(out[::3], x_ref[::3])
    many = masked_sample(toy_model, x_ref[:1, None], mask[:1, None], NoiseSchedule(1000), 4, shape=(3, 1, 4),
                         generator=torch.Generator().manual_seed(2))
    assert many.shape == (3, 1, 4) and torch.equal(many, x_ref[:1, None].expand(3, 1, 4))


@pytest.mark.parametrize(("steps", "length", "n_sample"), [(4, 1, 2), (10, 3, 3), (20, 5, 1), (25, 10, 4)])
def test_repaint_runs_the_expected_number_of_model_calls(steps, length, n_sample):
    calls = []

    def counting(x: torch.Tensor, t: int) -> torch.Tensor:
        calls.append(t)
        return toy_model(x, t)

    x_ref, mask = reference_and_mask()
    masked_sample(counting, x_ref, mask, NoiseSchedule(1000), steps, repaint=RePaint(length, n_sample),
                  generator=torch.Generator().manual_seed(0))
    jump_points = len(range(0, steps - length, length))
    assert len(calls) == steps + length * (n_sample - 1) * jump_points
    assert sorted(set(calls)) == sorted(ddim_timesteps(1000, steps, "trailing").tolist())
    assert calls[-1] == ddim_timesteps(1000, steps, "trailing")[-1]


def test_repaint_levels_walk():
    assert repaint_levels(4, RePaint(1, 2)) == [3, 2, 3, 2, 1, 2, 1, 0, 1, 0, -1]
    assert repaint_levels(3) == [2, 1, 0, -1]
    with pytest.raises(ValueError, match="jump_length"):
        RePaint(0, 2)


def test_masked_sampler_is_deterministic_for_a_seed():
    x_ref, mask = reference_and_mask()

    def run(seed: int) -> torch.Tensor:
        return masked_sample(toy_model, x_ref, mask, NoiseSchedule(1000), 6, eta=0.5, repaint=RePaint(2, 2),
                             generator=torch.Generator().manual_seed(seed))

    assert torch.equal(run(3), run(3)) and not torch.equal(run(3), run(4))


def test_sampler_object_equals_the_functions():
    from olsd_ros.diffusion import NoiseSchedule, Sampler, masked_sample, sample

    schedule = NoiseSchedule(1000, "cosine")
    sampler = Sampler(schedule, "sample", "ddim", 0.0, "trailing", 1.0)

    def model_fn(x, t):
        return torch.tanh(x * 0.5 + t / 1000.0)

    a = sampler.sample(model_fn, (2, 3, 4), 5, torch.Generator().manual_seed(3))
    b = sample(model_fn, (2, 3, 4), schedule, 5, "sample", "ddim", 0.0, "trailing", 1.0,
               torch.Generator().manual_seed(3))
    torch.testing.assert_close(a, b)
    ref, mask = torch.ones(2, 3, 4), (torch.arange(4) < 2).float().expand(2, 3, 4)
    c = sampler.masked(model_fn, ref, mask, 5, generator=torch.Generator().manual_seed(3))
    d = masked_sample(model_fn, ref, mask, schedule, 5, "sample", "ddim", 0.0, "trailing", 1.0,
                      generator=torch.Generator().manual_seed(3))
    torch.testing.assert_close(c, d)
    assert (c[..., :2] == 1).all() and not torch.equal(a, c)
    with pytest.raises(ValueError):
        Sampler(schedule, "score")
