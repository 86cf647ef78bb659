"""NAO's bottom camera: mounting, footprint on the floor, matrices and YUV422 packing."""

from __future__ import annotations

import math

import numpy as np
import pytest

from robot.core.nao import RESOLUTIONS, CameraSpec
from robot.core.scenario import Pose
from robot.core.view_geometry import camera_pose, ground_footprint
from robot.sim.camera import (
    add_image_noise,
    add_salt_and_pepper,
    dim,
    projection_matrix,
    view_matrix,
)


def test_footprint_of_the_default_camera():
    fp = ground_footprint(CameraSpec())
    assert fp.near_m == pytest.approx(0.104, abs=0.002)
    assert fp.far_m == pytest.approx(0.668, abs=0.002)
    assert fp.near_width_m == pytest.approx(0.482, abs=0.003)
    assert fp.far_width_m == pytest.approx(0.816, abs=0.003)
    left, right = fp.corners[0], fp.corners[1]
    assert left[1] > 0 > right[1]  # image left is the robot's left (+y)


def test_footprint_matches_a_hand_computation():
    spec = CameraSpec(head_pitch_rad=0.0, forward_m=0.0, above_axis_m=0.0)
    fp = ground_footprint(spec)
    down = math.radians(39.7)
    half = math.radians(47.6) / 2
    assert fp.near_m == pytest.approx(0.464 / math.tan(down + half))
    assert fp.far_m == pytest.approx(0.464 / math.tan(down - half))


def test_head_pitch_lowers_the_camera_and_shortens_the_view():
    level, nodded = CameraSpec(head_pitch_rad=0.0), CameraSpec()
    assert level.mount() == pytest.approx((0.05071, 0.464))
    assert nodded.mount()[1] < level.mount()[1]
    assert ground_footprint(nodded).far_m < ground_footprint(level).far_m


def test_looking_above_the_horizon_has_no_footprint():
    with pytest.raises(ValueError, match="horizon"):
        ground_footprint(CameraSpec(pitch_deg=0.0, head_pitch_rad=0.0))


def test_resolution_presets():
    assert set(RESOLUTIONS) == {"160x120", "320x240", "640x480"}
    spec = CameraSpec.preset("320x240")
    assert (spec.width, spec.height, spec.hfov_deg) == (320, 240, 60.9)
    with pytest.raises(ValueError, match="unknown resolution '100x100'"):
        CameraSpec().with_resolution("100x100")


def test_view_matrix_maps_the_eye_to_the_origin_and_the_axis_to_minus_z():
    spec, pose = CameraSpec(), Pose(0.3, -0.2, 0.7)
    eye, target, _ = camera_pose(spec, pose)
    view = np.array(view_matrix(spec, pose)).reshape(4, 4).T  # column-major
    np.testing.assert_allclose(view @ np.append(eye, 1.0), [0, 0, 0, 1], atol=1e-12)
    np.testing.assert_allclose(view @ np.append(target, 1.0), [0, 0, -1, 1], atol=1e-12)


def test_projection_puts_the_field_of_view_edges_on_the_image_border():
    spec = CameraSpec()
    proj = np.array(projection_matrix(spec)).reshape(4, 4).T
    x = math.tan(math.radians(spec.hfov_deg) / 2)
    y = math.tan(math.radians(spec.vfov_deg) / 2)
    clip = proj @ np.array([x, y, -1.0, 1.0])
    np.testing.assert_allclose(clip[:2] / clip[3], [1.0, 1.0])


def test_image_noise_is_seeded_and_zero_sigma_is_identity():
    frame = np.full((6, 8, 3), 128, dtype=np.uint8)
    assert add_image_noise(frame, 0.0, np.random.default_rng(0)) is frame
    a = add_image_noise(frame, 5.0, np.random.default_rng(3))
    b = add_image_noise(frame, 5.0, np.random.default_rng(3))
    np.testing.assert_array_equal(a, b)
    assert 2.0 < np.std(a.astype(float)) < 8.0


def test_salt_and_pepper_hits_about_the_fraction_with_black_and_white_only():
    frame = np.full((100, 120, 3), 128, dtype=np.uint8)
    assert add_salt_and_pepper(frame, 0.0, np.random.default_rng(0)) is frame
    noisy = add_salt_and_pepper(frame, 0.1, np.random.default_rng(4))
    hit = (noisy != 128).any(axis=-1)
    assert 0.08 < hit.mean() < 0.12
    values = noisy[hit]
    assert set(np.unique(values)) == {0, 255} and (values == values[:, :1]).all()  # grey pixels
    assert 0.4 < (values[:, 0] == 255).mean() < 0.6
    assert frame[0, 0, 0] == 128  # the input is left alone


def test_dim_scales_rounds_and_clips_and_full_light_is_identity():
    frame = np.array([[[255, 100, 1], [0, 200, 50]]], dtype=np.uint8)
    assert dim(frame, 1.0) is frame
    np.testing.assert_array_equal(dim(frame, 0.5), [[[128, 50, 0], [0, 100, 25]]])
    np.testing.assert_array_equal(dim(frame, 2.0), [[[255, 200, 2], [0, 255, 100]]])
    assert dim(frame, 0.5).dtype == np.uint8
