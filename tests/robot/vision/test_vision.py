"""The vision pipeline: YUYV frame -> RGB -> labels -> 5x5 view grid (robot/vision/pipeline.py)."""

from __future__ import annotations

import dataclasses
import re

import cv2
import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from robot.core import grid as grid_module
from robot.core.grid import ViewGrid
from robot.vision import (
    DECODERS,
    LABELS,
    UNKNOWN,
    Prototype,
    VisionError,
    VisionPipeline,
    cell_bounds,
    dilate,
    load_vision_config,
    low_pass,
    mode_filter,
    rgb_to_yuyv,
    segment,
    shrink,
    view_grid,
    yuyv_to_rgb,
)
from robot.vision import pipeline as pipeline_module

OBSTACLE, DANGER, FREE, TARGET = range(4)
RED, YELLOW, GREEN, BLUE = (255, 0, 0), (255, 255, 0), (0, 255, 0), (0, 0, 255)
PALETTE = {  # the authors' arena colours and the label each must get
    "red": (RED, OBSTACLE), "yellow": (YELLOW, DANGER), "green": (GREEN, FREE),
    "cyan": ((0, 255, 255), FREE), "blue": (BLUE, TARGET), "magenta": ((255, 0, 255), UNKNOWN),
    "white": ((255, 255, 255), UNKNOWN), "black": ((0, 0, 0), UNKNOWN),
}
CONFIG = load_vision_config()


def flat(rgb: tuple[int, int, int], width: int = 160, height: int = 120) -> np.ndarray:
    return np.full((height, width, 3), rgb, np.uint8)


def yuyv(y: int, u: int, v: int, width: int = 2) -> np.ndarray:
    frame = np.empty((1, width, 2), np.uint8)
    frame[..., 0] = y
    frame[0, 0::2, 1] = u
    frame[0, 1::2, 1] = v
    return frame


def _corner_scene(scale: int = 1) -> np.ndarray:
    """Green floor; the near-left corner red (rows 63.., columns 0..63 at 160x120)."""
    rgb = flat(GREEN, 160 * scale, 120 * scale)
    rgb[63 * scale:, :64 * scale] = RED
    return rgb


def raises(message: str) -> pytest.RaisesExc[VisionError]:
    """Expect a VisionError whose message contains ``message``, literally."""
    return pytest.raises(VisionError, match=re.escape(message))


def pipeline(**changes: object) -> VisionPipeline:
    return VisionPipeline(dataclasses.replace(CONFIG, **changes))


# ---------------------------------------------------------------- colour


@pytest.mark.parametrize(("yuv", "rgb"), [
    ((128, 128, 128), (128, 128, 128)),
    ((100, 128, 200), (182, 58, 100)),  # R = Y + 1.13983 V', G = Y - 0.58060 V'
    ((100, 200, 128), (100, 72, 246)),  # G = Y - 0.39465 U', B = Y + 2.03211 U'
    ((255, 128, 255), (255, 181, 255)),  # saturates at 255
    ((16, 128, 128), (16, 16, 16)),  # eq. 1 has no studio-range offset
])
def test_paper_decoder_applies_eq_1(yuv, rgb):
    assert tuple(yuyv_to_rgb(yuyv(*yuv))[0, 0]) == rgb
    assert tuple(yuyv_to_rgb(yuyv(*yuv), "paper")[0, 1]) == rgb


@pytest.mark.parametrize(("yuv", "rgb"), [
    ((16, 128, 128), (0, 0, 0)), ((235, 128, 128), (255, 255, 255)),
    ((128, 128, 128), (130, 130, 130)), ((100, 128, 200), (213, 39, 98)),
])
def test_bt601_decoder_is_opencvs_studio_range(yuv, rgb):
    frame = yuyv(*yuv)
    assert tuple(yuyv_to_rgb(frame, "bt601")[0, 0]) == rgb
    np.testing.assert_array_equal(yuyv_to_rgb(frame, "bt601"),
                                  cv2.cvtColor(frame, cv2.COLOR_YUV2RGB_YUYV))


def test_each_pixel_pair_shares_its_chroma():
    frame = np.concatenate([yuyv(128, 128, 200), yuyv(128, 200, 128)], axis=1)
    rgb = yuyv_to_rgb(frame)
    assert tuple(rgb[0, 0]) == tuple(rgb[0, 1]) == (210, 86, 128)
    assert tuple(rgb[0, 2]) == tuple(rgb[0, 3]) == (128, 100, 255)


def test_eq_1_desaturates_a_bt601_stream():
    frame = rgb_to_yuyv(flat(RED, 2, 1))
    assert tuple(yuyv_to_rgb(frame, "bt601")[0, 0]) == (254, 0, 0)
    assert tuple(yuyv_to_rgb(frame, "paper")[0, 0]) == (209, 31, 4)


@given(st.tuples(*[st.integers(0, 255)] * 3), st.integers(1, 4), st.integers(1, 3))
def test_bt601_round_trip_keeps_flat_colours_within_2_levels(rgb, pairs, rows):
    image = flat(rgb, 2 * pairs, rows)
    decoded = yuyv_to_rgb(rgb_to_yuyv(image), "bt601")
    assert np.abs(decoded.astype(int) - image).max() <= 2


@given(st.tuples(*[st.integers(40, 215)] * 3))
def test_paper_round_trip_keeps_unclipped_colours_within_2_levels(rgb):
    image = flat(rgb, 4, 2)
    frame = rgb_to_yuyv(image, "paper")
    np.testing.assert_array_equal(frame[..., 0], cv2.cvtColor(image, cv2.COLOR_RGB2YUV)[..., 0])
    if frame[..., 1].min() > 0 and frame[..., 1].max() < 255:  # analog chroma did not clip
        assert np.abs(yuyv_to_rgb(frame, "paper").astype(int) - image).max() <= 2


def test_encoder_averages_the_chroma_of_each_pixel_pair():
    frame = rgb_to_yuyv(np.array([[RED, BLUE]], np.uint8))
    assert frame.shape == (1, 2, 2)
    assert tuple(frame[0, :, 0]) == (81, 41)  # each pixel keeps its own luma, 16 + 219 Y
    assert tuple(frame[0, :, 1]) == (165, 175)  # U = (90 + 240) / 2, V = (240 + 110) / 2


@pytest.mark.parametrize(("frame", "message"), [
    (np.zeros((120, 160, 3), np.uint8),
     "expected a YUYV frame of shape (H, W, 2), got (120, 160, 3)"),
    (np.zeros((120, 160), np.uint8),
     "expected a YUYV frame of shape (H, W, 2), got (120, 160)"),
    (np.zeros((120, 160, 2), np.float32), "expected a YUYV frame of dtype uint8, got float32"),
    (np.zeros((120, 161, 2), np.uint8),
     "YUYV needs an even width (one U, V pair per two pixels), got width 161"),
    (np.zeros((0, 160, 2), np.uint8),
     "expected a YUYV frame with at least one pixel, got shape (0, 160, 2)"),
    ([[0, 0]], "expected a YUYV frame as a numpy array, got list"),
])
def test_bad_frames_are_refused_with_a_clear_message(frame, message):
    with raises(message):
        yuyv_to_rgb(frame)
    with raises(message):
        VisionPipeline(CONFIG).process(frame)


def test_bad_codec_arguments_are_refused():
    with raises("unknown decoder 'yuv', expected one of paper, bt601"):
        yuyv_to_rgb(yuyv(0, 0, 0), "yuv")
    with raises("unknown encoder 'jpeg'"):
        rgb_to_yuyv(flat(RED, 2, 1), "jpeg")
    with raises("even width"):
        rgb_to_yuyv(flat(RED, 3, 1))
    with raises("expected an RGB image of shape (H, W, 3)"):
        rgb_to_yuyv(np.zeros((2, 2), np.uint8))


@pytest.mark.parametrize("scale", [2, 4])
def test_shrinking_a_blown_up_frame_gives_the_small_frame_back(scale):
    assert np.array_equal(shrink(rgb_to_yuyv(_corner_scene(scale)), 160),
                          rgb_to_yuyv(_corner_scene()))


def test_shrink_keeps_flat_colours_at_any_ratio_and_leaves_small_frames_alone():
    colour = (10, 200, 30)
    small = shrink(rgb_to_yuyv(flat(colour, 800, 600)), 160)
    assert small.shape == (120, 160, 2)
    np.testing.assert_array_equal(small, rgb_to_yuyv(flat(colour)))
    frame = rgb_to_yuyv(flat(colour))
    assert shrink(frame, 160) is frame
    assert shrink(frame, 320) is frame
    with raises("shrink: expected an even width >= 2, found 81"):
        shrink(frame, 81)


def test_low_pass_spreads_a_point_as_the_3x3_gaussian():
    image = np.zeros((5, 5, 3), np.uint8)
    image[2, 2] = 255
    blurred = low_pass(image)[:, :, 0]
    np.testing.assert_array_equal(blurred[1:4, 1:4], [[16, 32, 16], [32, 64, 32], [16, 32, 16]])
    assert blurred[0].sum() == blurred[:, 0].sum() == 0


@given(st.integers(0, 2**32 - 1), st.sampled_from([3, 5, 7]))
def test_low_pass_agrees_with_opencvs_gaussian_blur(seed, ksize):
    image = np.random.default_rng(seed).integers(0, 256, (12, 16, 3)).astype(np.uint8)
    expected = cv2.GaussianBlur(image, (ksize, ksize), 0).astype(int)
    assert np.abs(low_pass(image, ksize).astype(int) - expected).max() <= 1


def test_low_pass_of_size_1_is_the_identity_and_even_sizes_are_refused():
    image = np.random.default_rng(0).integers(0, 256, (4, 6, 3)).astype(np.uint8)
    np.testing.assert_array_equal(low_pass(image, 1), image)
    with raises("low_pass.ksize: expected an odd integer >= 1, found 2"):
        low_pass(image, 2)


# ---------------------------------------------------------------- segmentation


@pytest.mark.parametrize("encoder", DECODERS)
@pytest.mark.parametrize("decoder", DECODERS)
@pytest.mark.parametrize("name", PALETTE)
def test_every_palette_colour_survives_encoding_and_decoding(name, decoder, encoder):
    rgb, label = PALETTE[name]
    decoded = yuyv_to_rgb(rgb_to_yuyv(flat(rgb, 8, 4), encoder), decoder)
    assert (segment(low_pass(decoded), CONFIG.prototypes) == label).all()
    expected = ViewGrid.uniform("obstacle" if label == UNKNOWN else grid_module.CLASSES[label])
    assert pipeline(decoder=decoder).process(rgb_to_yuyv(flat(rgb), encoder)) == expected


def _nearest(image: np.ndarray, prototypes: list[Prototype]) -> np.ndarray:
    points = np.array([p.point for p in prototypes])
    distances = ((image[:, :, None, :].astype(int) - points) ** 2).sum(axis=3)
    labels = np.array([LABELS.index(p.label) for p in prototypes])
    return labels[distances.argmin(axis=2)]


_prototype = st.builds(Prototype, name=st.just("p"), rgb=st.tuples(*[st.integers(0, 255)] * 3),
                       label=st.sampled_from(LABELS), offset=st.integers(0, 255))


@given(st.lists(_prototype, min_size=1, max_size=16), st.integers(0, 2**32 - 1))
def test_segmentation_is_the_exact_nearest_prototype(prototypes, seed):
    image = np.random.default_rng(seed).integers(0, 256, (6, 8, 3)).astype(np.uint8)
    image[0, 0], image[0, 1] = (0, 0, 0), (255, 255, 255)
    np.testing.assert_array_equal(segment(image, prototypes), _nearest(image, prototypes))


def test_exact_ties_go_to_the_prototype_listed_first():
    grey = flat((100, 100, 100), 2, 1)  # as far from red as from green and blue
    assert (segment(grey, CONFIG.prototypes) == OBSTACLE).all()
    greens_first = sorted(CONFIG.prototypes, key=lambda p: p.name != "green")
    assert (segment(grey, greens_first) == FREE).all()
    light_grey = flat((180, 180, 180), 2, 1)  # as far from yellow as from cyan and magenta
    assert (segment(light_grey, CONFIG.prototypes) == DANGER).all()


@pytest.mark.parametrize("greens_first", [False, True])
def test_the_pipeline_labels_each_pixel_by_its_nearest_prototype(greens_first):
    # the pipeline looks labels up in a colour table filled from the palette: the same labels
    # as the brute-force nearest prototype, exact ties (grey 100, light grey 180) included
    prototypes = sorted(CONFIG.prototypes, key=lambda p: greens_first and p.name != "green")
    frame = np.random.default_rng(5).integers(0, 256, (120, 160, 2)).astype(np.uint8)
    stages = pipeline(prototypes=tuple(prototypes)).process_stages(frame)
    np.testing.assert_array_equal(stages.labels, _nearest(stages.blurred, prototypes))
    colours = np.random.default_rng(6).integers(0, 256, (1, 20_000, 3)).astype(np.uint8)
    colours[0, :4] = (100, 100, 100), (180, 180, 180), (0, 0, 0), (255, 255, 255)
    table = pipeline_module._colour_table(tuple(prototypes))
    np.testing.assert_array_equal(table(colours), _nearest(colours, prototypes))
    assert table(colours)[0, 0] == (FREE if greens_first else OBSTACLE)


def test_the_outward_offset_makes_black_win_less_often():
    dark_grey = flat((60, 60, 60), 2, 1)
    assert (segment(dark_grey, CONFIG.prototypes) == OBSTACLE).all()  # black sits at -96
    no_offset = [dataclasses.replace(p, offset=0) for p in CONFIG.prototypes]
    assert (segment(dark_grey, no_offset) == UNKNOWN).all()
    white = next(p for p in CONFIG.prototypes if p.name == "white")
    assert white.point == (351, 351, 351)
    assert Prototype("", (255, 0, 0), "obstacle", 10).point == (265, -10, -10)


@pytest.mark.parametrize(("args", "message"), [
    (("red", (256, 0, 0), "obstacle"),
     "segmentation.prototypes.red.rgb: expected three integers in 0..255, found (256, 0, 0)"),
    (("red", (255, 0), "obstacle"), "red.rgb: expected three integers in 0..255"),
    (("red", (255, 0, 0), "wall"), "segmentation.prototypes.red.class: expected one of obstacle, "
                                   "danger, free, target, unknown, found 'wall'"),
    (("red", (255, 0, 0), "obstacle", -1),
     "segmentation.prototypes.red.offset: expected an integer in 0..255, found -1"),
])
def test_bad_prototypes_are_refused(args, message):
    with raises(message):
        Prototype(*args)


def test_palette_size_is_bounded():
    red = Prototype("red", RED, "obstacle")
    with raises("expected 1 to 16 prototypes, found 0"):
        segment(flat(RED, 2, 1), [])
    with raises("expected 1 to 16 prototypes, found 17"):
        segment(flat(RED, 2, 1), [red] * 17)


# ---------------------------------------------------------------- mode filter


def _stripes(widths: list[int], labels: list[int], height: int) -> np.ndarray:
    return np.repeat(np.array(labels, np.uint8), widths)[None, :].repeat(height, axis=0)


def _salt_and_pepper(clean: np.ndarray, spacing: int, seed: int) -> np.ndarray:
    """One random label on a lattice of ``spacing`` px: at most one per 5x5 window."""
    noisy = clean.copy()
    lattice = noisy[2::spacing, 2::spacing]
    lattice[...] = np.random.default_rng(seed).integers(0, 5, lattice.shape)
    return noisy


def test_mode_filter_removes_salt_and_pepper_noise_and_restores_the_grid():
    # the authors' five cell columns as obstacle, danger, free, target, free stripes
    clean = _stripes([32] * 5, [OBSTACLE, DANGER, FREE, TARGET, FREE], 120)
    noisy = _salt_and_pepper(clean, 5, seed=7)
    assert np.count_nonzero(noisy != clean) > 500
    bounds = cell_bounds(160, 120)
    assert view_grid(noisy, bounds) != view_grid(clean, bounds)
    np.testing.assert_array_equal(mode_filter(noisy), clean)
    restored = view_grid(mode_filter(noisy), bounds)
    assert restored == view_grid(clean, bounds)
    assert restored.obstacle[:, 0].tolist() == [1.0] * 5
    assert restored.target[:, 3].tolist() == [1.0] * 5


@given(st.lists(st.tuples(st.integers(5, 30), st.integers(0, 4)), min_size=1, max_size=6),
       st.integers(5, 9), st.integers(0, 2**32 - 1), st.booleans())
def test_mode_filter_restores_any_striped_image(stripes, spacing, seed, transpose):
    widths, labels = zip(*stripes, strict=True)
    clean = _stripes(list(widths), list(labels), 40)
    clean = np.ascontiguousarray(clean.T) if transpose else clean
    np.testing.assert_array_equal(mode_filter(_salt_and_pepper(clean, spacing, seed)), clean)


@pytest.mark.parametrize("ring", [DANGER, OBSTACLE])
def test_mode_filter_ties_go_to_the_more_cautious_label(ring):
    # 3x3 window: four free, four of `ring`, a target in the middle -> a 4:4 tie
    labels = np.array([[FREE, ring, FREE], [ring, TARGET, ring], [FREE, ring, FREE]], np.uint8)
    assert mode_filter(labels, size=3)[1, 1] == ring


def test_mode_filter_of_size_1_or_of_one_label_changes_nothing():
    labels = np.random.default_rng(0).integers(0, 5, (12, 16)).astype(np.uint8)
    np.testing.assert_array_equal(mode_filter(labels, size=1), labels)
    uniform = np.full((12, 16), TARGET, np.uint8)
    np.testing.assert_array_equal(mode_filter(uniform), uniform)


def test_mode_filter_checks_its_arguments():
    labels = np.zeros((8, 8), np.uint8)
    with raises("mode_filter.size: expected an odd integer >= 1, found 4"):
        mode_filter(labels, 4)
    with raises("expected labels 0..4, found 5"):
        mode_filter(labels + 5)
    with raises("expected a label image of dtype uint8, got int64"):
        mode_filter(labels.astype(np.int64))


# ---------------------------------------------------------------- dilation


def test_dilation_grows_an_obstacle_by_the_iterations():
    labels = np.full((120, 160), FREE, np.uint8)
    labels[60, 80] = OBSTACLE
    rows, cols = np.nonzero(dilate(labels, 10) == OBSTACLE)
    assert (rows.min(), rows.max(), cols.min(), cols.max()) == (50, 70, 70, 90)
    assert len(rows) == 21 * 21


@given(st.integers(0, 2**32 - 1), st.integers(0, 6))
def test_dilation_equals_repeated_3x3_dilations(seed, iterations):
    labels = np.random.default_rng(seed).choice(5, (20, 24), p=[0.03, 0.1, 0.6, 0.07, 0.2])
    labels = labels.astype(np.uint8)
    grown = cv2.dilate((labels == OBSTACLE).view(np.uint8), np.ones((3, 3), np.uint8),
                       iterations=iterations).view(bool)
    expected = labels.copy()
    expected[grown & (labels != TARGET)] = OBSTACLE
    np.testing.assert_array_equal(dilate(labels, iterations), expected)


def test_dilation_never_overwrites_the_target():
    labels = np.full((40, 40), UNKNOWN, np.uint8)
    labels[:, :10] = OBSTACLE
    labels[15:20, 12:16] = TARGET
    out = dilate(labels, 10)
    assert (out[15:20, 12:16] == TARGET).all()
    assert (out[:, :20][labels[:, :20] != TARGET] == OBSTACLE).all()  # unknown is grown over
    assert (out[:, 20:] == UNKNOWN).all()


def test_danger_grows_only_when_asked_and_never_over_obstacles():
    labels = np.full((30, 60), FREE, np.uint8)
    labels[:, 20:30] = DANGER
    labels[:, 30:40] = OBSTACLE
    assert (dilate(labels, 5)[:, 25:30] == OBSTACLE).all()
    assert (dilate(labels, 5)[:, 15:20] == FREE).all()
    both = dilate(labels, 5, classes=("obstacle", "danger"))
    assert (both[:, 15:25] == DANGER).all()
    assert (both[:, 25:45] == OBSTACLE).all()  # obstacle wins where both grow
    only_danger = dilate(labels, 5, classes=("danger",))
    assert (only_danger[:, 30:40] == OBSTACLE).all()
    assert (only_danger[:, 40:45] == FREE).all()


def test_dilation_checks_its_arguments():
    labels = np.zeros((8, 8), np.uint8)
    np.testing.assert_array_equal(dilate(labels, 0), labels)
    with raises("expansion.iterations: expected an integer >= 0, found -1"):
        dilate(labels, -1)
    with raises("dilate: can grow obstacle or danger, found 'free'"):
        dilate(labels, 1, classes=("free",))


# ---------------------------------------------------------------- view_grid


def _labels(fill: int, width: int = 160, height: int = 120) -> np.ndarray:
    return np.full((height, width), fill, np.uint8)


def test_fractions_count_each_class_per_cell():
    labels = _labels(FREE)
    labels[93:120, 0:8] = OBSTACLE  # cell (4, 0): 27 x 32 pixels, a quarter of its columns
    labels[0:23, 128:160][:, :16] = TARGET  # cell (0, 4): half
    labels[40:63, 64:96][:1] = DANGER  # cell (2, 2): one row of 23
    grid = view_grid(labels, cell_bounds(160, 120))
    assert grid.obstacle[4, 0] == 0.25
    assert grid.free[4, 0] == 0.75
    assert grid.target[0, 4] == 0.5
    assert grid.danger[2, 2] == 1 / 23
    assert grid.free[2, 2] == 22 / 23
    assert grid.free[1, 1] == 1.0


def test_unknown_pixels_are_left_out_of_the_denominator():
    labels = _labels(UNKNOWN)
    labels[63:93, 96:128][:, :8] = DANGER  # cell (3, 3): 8 of 32 columns classified
    labels[63:93, 96:128][:, 8:16] = FREE
    grid = view_grid(labels, cell_bounds(160, 120))
    assert grid.danger[3, 3] == 0.5
    assert grid.free[3, 3] == 0.5


def test_a_cell_without_classified_pixels_is_obstacle():
    labels = _labels(FREE)
    labels[0:23, 0:32] = UNKNOWN
    grid = view_grid(labels, cell_bounds(160, 120))
    assert grid.obstacle[0, 0] == 1.0
    assert grid.probabilities[:, 0, 0].sum() == 1.0
    assert grid.free[0, 1] == 1.0
    assert view_grid(_labels(UNKNOWN), cell_bounds(160, 120)) == ViewGrid.uniform("obstacle")


@given(st.integers(5, 64), st.integers(5, 64), st.integers(0, 2**32 - 1))
def test_fractions_sum_to_one_and_match_a_pixel_count(width, height, seed):
    labels = np.random.default_rng(seed).integers(0, 5, (height, width)).astype(np.uint8)
    bounds = cell_bounds(width, height)
    grid = view_grid(labels, bounds)
    np.testing.assert_allclose(grid.probabilities.sum(axis=0), 1.0, atol=1e-12)
    (r0, r1), (c0, c1) = bounds.rows[2], bounds.cols[1]
    cell = labels[r0:r1, c0:c1]
    classified = np.count_nonzero(cell < UNKNOWN)
    if classified:
        assert grid.target[2, 1] == np.count_nonzero(cell == TARGET) / classified


def test_view_grid_checks_its_labels():
    bounds = cell_bounds(160, 120)
    with raises("view_grid: labels of shape (120, 161) do not fit cells for 160x120 pixels"):
        view_grid(_labels(FREE, width=161), bounds)
    with raises("expected a label image of dtype uint8, got int64"):
        view_grid(np.full((120, 160), FREE), bounds)
    with raises("expected labels 0..4, found 7"):
        view_grid(_labels(7), bounds)
    with raises("expected a label image as a numpy array, got list"):
        view_grid([[0]], bounds)


# ---------------------------------------------------------------- the whole pipeline


@pytest.mark.parametrize("decoder", DECODERS)
def test_a_red_near_left_corner_makes_the_near_left_cells_obstacle(decoder):
    grid = pipeline(decoder=decoder).process(rgb_to_yuyv(_corner_scene()))
    obstacle = grid.obstacle
    assert obstacle[3:, :2].tolist() == [[1.0, 1.0], [1.0, 1.0]]
    assert obstacle[2, :2].tolist() == [10 / 23, 10 / 23]  # grown 10 rows up: rows 53..62
    assert obstacle[3:, 2].tolist() == [10 / 32, 10 / 32]  # grown 10 columns right
    assert (obstacle[:2] == 0).all() and (obstacle[:, 3:] == 0).all()
    assert (grid.danger == 0).all()  # the blurred red/green edge is not read as danger
    np.testing.assert_allclose(grid.free, 1 - obstacle, atol=1e-12)


def test_process_stages_shows_every_stage():
    stages = VisionPipeline(CONFIG).process_stages(rgb_to_yuyv(_corner_scene()))
    assert stages.rgb.shape == stages.blurred.shape == (120, 160, 3)
    assert stages.labels.shape == stages.filtered.shape == stages.expanded.shape == (120, 160)
    assert stages.labels[100, 10] == OBSTACLE and stages.labels[10, 10] == FREE
    assert stages.expanded[55, 10] == OBSTACLE and stages.filtered[55, 10] == FREE
    assert stages.grid == VisionPipeline(CONFIG).process(rgb_to_yuyv(_corner_scene()))


@pytest.mark.parametrize("scale", [2, 4])
def test_larger_frames_are_reduced_to_the_authors_resolution(scale):
    frame = rgb_to_yuyv(_corner_scene(scale))
    stages = VisionPipeline(CONFIG).process_stages(frame)
    assert stages.expanded.shape == (120, 160)
    assert stages.grid == VisionPipeline(CONFIG).process(rgb_to_yuyv(_corner_scene()))


def test_full_resolution_processing_scales_the_dilation():
    grid = pipeline(working_width=None).process(rgb_to_yuyv(_corner_scene(2)))
    assert grid.obstacle[2, :2].tolist() == [20 / 46, 20 / 46]  # 20 px at 320 wide
    assert grid.obstacle[3:, 2].tolist() == [20 / 64, 20 / 64]


def test_a_target_far_ahead_and_grown_danger():
    rgb = flat(GREEN)
    rgb[:23, 64:96] = BLUE
    rgb[63:93, 64:96] = YELLOW
    frame = rgb_to_yuyv(rgb)
    grid = VisionPipeline(CONFIG).process(frame)
    # the 5x5 mode filter rounds each convex corner by 3 pixels (the corner and its two
    # neighbours have 9 and 12 votes of 25); the top corners touch the border and stay
    assert grid.target[0, 2] == (23 * 32 - 6) / (23 * 32)
    assert grid.target.sum() == grid.target[0, 2]
    assert grid.danger[3, 2] == (30 * 32 - 12) / (30 * 32)
    assert grid.danger[3, 1] == grid.danger[2, 2] == 0.0
    grown = pipeline(dilate_danger=True).process(frame)
    assert grown.danger[3, 2] == 1.0
    assert grown.danger[3, 1] == grown.danger[3, 3] == 10 / 32
    assert (grown.danger[2, 2], grown.danger[4, 2]) == (10 / 23, 10 / 27)


@pytest.mark.parametrize(("frame", "expected"), [
    (rgb_to_yuyv(flat((0, 0, 0))), "obstacle"),  # black is unknown, and unknown is unsafe
    (rgb_to_yuyv(flat((255, 255, 255))), "obstacle"),
    (np.full((120, 160, 2), 255, np.uint8), "obstacle"),  # decodes to magenta: unknown
    (np.zeros((120, 160, 2), np.uint8), "free"),  # U = V = 0 is a strong green, not black
])
def test_black_white_and_saturated_frames_have_a_defined_grid(frame, expected):
    for decoder in DECODERS:
        assert pipeline(decoder=decoder).process(frame) == ViewGrid.uniform(expected)


def test_pipeline_refuses_frames_below_5x5_cells():
    with raises("at least 5x5 pixels at the working resolution, got 4x4"):
        VisionPipeline(CONFIG).process(np.zeros((4, 4, 2), np.uint8))


def test_default_pipeline_loads_the_packaged_config():
    assert VisionPipeline().config == CONFIG
    with raises("VisionPipeline: expected a VisionConfig, got NoneType"):
        VisionPipeline(None)


# ---------------------------------------------------------------- configuration


def test_packaged_config_holds_the_authors_values():
    assert (CONFIG.decoder, CONFIG.working_width, CONFIG.blur_ksize) == ("paper", 160, 3)
    assert (CONFIG.mode_size, CONFIG.dilation_iterations, CONFIG.dilate_danger) == (5, 10, False)
    assert CONFIG.dilate_classes == ("obstacle",)
    assert [(p.name, p.label, p.offset) for p in CONFIG.prototypes] == [
        ("red", "obstacle", 0), ("yellow", "danger", 0), ("green", "free", 0),
        ("cyan", "free", 0), ("blue", "target", 0), ("magenta", "unknown", 0),
        ("white", "unknown", 96), ("black", "unknown", 96)]
    assert {p.name: p.rgb for p in CONFIG.prototypes}["cyan"] == (0, 255, 255)


@pytest.mark.parametrize(("width", "iterations"), [(160, 10), (320, 20), (640, 40), (80, 5),
                                                    (100, 6), (104, 7)])
def test_dilation_scales_with_the_width_rounding_half_up(width, iterations):
    assert CONFIG.dilation_at(width) == iterations


def test_a_file_overrides_only_the_keys_it_sets(tmp_path):
    path = tmp_path / "mine.yaml"
    path.write_text("decoder: {method: bt601}\nexpansion: {dilate_danger: true}\n")
    config = load_vision_config(path)
    assert config == dataclasses.replace(CONFIG, decoder="bt601", dilate_danger=True)
    path.write_text("segmentation:\n  prototypes:\n    red: {rgb: [255, 0, 0], class: obstacle}\n")
    assert load_vision_config(str(path)).prototypes == (Prototype("red", RED, "obstacle"),)
    path.write_text("")
    assert load_vision_config(path) == CONFIG


@pytest.mark.parametrize(("text", "message"), [
    ("mode_filter: {size: 4}", "mode_filter.size: expected an odd integer >= 1, found 4"),
    ("mode_filter: {size: true}", "mode_filter.size: expected an odd integer >= 1, found True"),
    ("mode_filter: {sise: 5}", "mode_filter.sise: unknown key (did you mean 'size'?)"),
    ("modefilter: {size: 5}", "modefilter: unknown key (did you mean 'mode_filter'?)"),
    ("colours: 1", "colours: unknown key (expected decoder, resolution, low_pass, "
                   "segmentation, mode_filter, expansion)"),
    ("low_pass: 3", "low_pass: expected a mapping, found 3"),
    ("low_pass: {ksize: 2}", "low_pass.ksize: expected an odd integer >= 1, found 2"),
    ("decoder: {method: yuv}", "decoder.method: expected one of paper, bt601, found 'yuv'"),
    ("resolution: {working_width: 161}",
     "resolution.working_width: expected an even integer >= 6, or null, found 161"),
    ("expansion: {iterations: -1}", "expansion.iterations: expected an integer >= 0, found -1"),
    ("expansion: {dilate_danger: 1}", "expansion.dilate_danger: expected true or false, found 1"),
    ("segmentation: {prototypes: []}", "segmentation.prototypes: expected a mapping of colour "
                                       "names to {rgb, class, offset}, found []"),
    ("segmentation: {prototypes: {red: {rgb: [255, 0], class: obstacle}}}",
     "segmentation.prototypes.red.rgb: expected three integers in 0..255, found [255, 0]"),
    ("segmentation: {prototypes: {red: {rgb: [255, 0, 0], klass: obstacle}}}",
     "segmentation.prototypes.red.klass: unknown key (did you mean 'class'?)"),
    ("segmentation: {prototypes: {red: {rgb: [255, 0, 0]}}}",
     "segmentation.prototypes.red.class: missing"),
    ("segmentation: {prototypes: {red: [255, 0, 0]}}",
     "segmentation.prototypes.red: expected a mapping with rgb, class and offset"),
    ("segmentation:\n  prototypes:\n" + "".join(
        f"    c{i}: {{rgb: [{i}, 0, 0], class: free}}\n" for i in range(17)),
     "segmentation.prototypes: expected 1 to 16 prototypes, found 17"),
    ("[1, 2]", "expected a mapping of sections, found [1, 2]"),
    ("mode_filter: {size: [", "invalid YAML at line 1, column 22: expected the node content"),
    ("!!python/object/apply:os.system ['true']", "invalid YAML at line 1, column 1"),
])
def test_config_errors_name_the_file_and_the_key(tmp_path, text, message):
    path = tmp_path / "vision.yaml"
    path.write_text(text)
    with pytest.raises(VisionError, match="^" + re.escape(f"{path}: {message}")):
        load_vision_config(path)


def test_unreadable_and_oversized_files_are_config_errors(tmp_path):
    with raises("missing.yaml: cannot read the file: No such file"):
        load_vision_config(tmp_path / "missing.yaml")
    big = tmp_path / "big.yaml"
    big.write_text("#" * 70_000)
    with raises("big.yaml: file larger than 65536 bytes"):
        load_vision_config(big)


def test_vision_config_validates_direct_construction():
    with raises("mode_filter.size: expected an odd integer >= 1, found 4"):
        dataclasses.replace(CONFIG, mode_size=4)
    with raises("segmentation.prototypes: expected a tuple of 1 to 16 Prototype, found ()"):
        dataclasses.replace(CONFIG, prototypes=())


def test_cell_bounds_is_reexported():
    assert cell_bounds is grid_module.cell_bounds
