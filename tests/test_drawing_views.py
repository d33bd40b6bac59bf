"""dqlesson.drawing.views: off-screen figures render the same bytes for the same state, leave
pyplot alone, and importing dqlesson.drawing imports no matplotlib."""
import subprocess
import sys

import matplotlib.pyplot as plt
import pytest
from matplotlib.figure import Figure

from dqlesson import drawing, widgets


def test_figure_view_renders_the_same_png_for_the_same_state(lesson_robot):
    figures = plt.get_fignums()
    view = drawing.FigureView()
    drawing.plot_robot(lesson_robot, 0.4, view.ax)
    first = view.png()
    assert first.startswith(b"\x89PNG") and view.png() == first
    assert plt.get_fignums() == figures  # not a pyplot figure


def test_figure_view_reset_gives_an_empty_figure_of_the_same_layout():
    view = drawing.FigureView(figsize=(4, 2), ncols=2)
    old = view.figure
    view.figure.colorbar(view.ax.pcolormesh([[0, 1]]), ax=view.ax)
    assert len(view.figure.axes) == 3
    view.reset()
    assert view.figure is not old and len(view.figure.axes) == 2 == len(view.axes)
    assert tuple(view.figure.get_size_inches()) == (4, 2)


def test_new_axes_keeps_given_axes_and_makes_a_figure_for_none(close_figures):
    ax = Figure().add_subplot()
    assert drawing.new_axes(ax) == [ax]
    made = drawing.new_axes(None, nrows=3, figsize=(5, 6), sharex=True)
    assert len(made) == 3 and made[0].figure in map(plt.figure, plt.get_fignums())
    assert made[1].get_shared_x_axes().joined(made[0], made[1])


def test_importing_drawing_imports_no_matplotlib():
    code = "import sys, dqlesson.drawing; print(sorted(m for m in sys.modules if m.startswith('matplotlib')))"
    assert subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout == "[]\n"


# ---------------------------------------------------------------------- drawing only what moves
import io  # noqa: E402

import numpy as np  # noqa: E402
import PIL.Image  # noqa: E402


def pixels(png):
    return np.asarray(PIL.Image.open(io.BytesIO(png)).convert("RGB")).astype(int)


def from_scratch(view):
    """The view's figure drawn whole, as if nothing were cached (every artist in one draw)."""
    moving = [a for a in view.figure.findobj() if a.get_animated()]
    for artist in moving:
        artist.set_animated(False)
    try:
        view.figure.canvas.draw()
        return drawing.encode_png(view.figure.canvas)
    finally:
        for artist in moving:
            artist.set_animated(True)


def assert_same_picture(shown, drawn):
    difference = np.abs(pixels(shown) - pixels(drawn))
    assert difference.shape[-1] == 3 and difference.mean() < 0.2, difference.mean()
    # antialiasing order at a few edges (of text, mostly: at least 11 pt, so about 0.1 % of the pixels)
    assert (difference > 48).mean() < 2e-3, (difference > 48).mean()


def test_moving_and_updated_artists_are_drawn_over_a_background_drawn_once(lesson_robot):
    view = drawing.FigureView(figsize=(3, 3))
    artist = drawing.RobotArtist(lesson_robot, 0.0, view.ax)
    view.animate(*artist.artists)
    first = view.png()
    for theta in (0.5, 1.0, 2.0):
        artist.set_theta(theta)
        with view.update() as (ax,):
            ax.plot([0, np.cos(theta)], [1, 1], "g-")
        assert_same_picture(view.png(), from_scratch(view))
    assert view.backgrounds_drawn == 1 and view.renders == 4 and first != view.png()
    with view.update():  # the previous update's artists are gone
        pass
    assert [line for line in view.ax.lines if line.get_color() == "g"] == []


def test_a_new_limit_draws_a_new_background_and_the_cache_is_bounded():
    view = drawing.FigureView(figsize=(2, 2), max_backgrounds=2)
    for top in (1, 2, 3, 1):
        view.ax.set_ylim(0, top)
        view.png()
    assert view.backgrounds_drawn == 4 and len(view._backgrounds) == 2  # 1 was evicted before it came back
    view.ax.set_ylim(0, 3)
    view.png()
    assert view.backgrounds_drawn == 4  # still cached


def test_a_tiled_axis_follows_its_limits_without_new_backgrounds(closed_run, lesson_robot):
    view = drawing.FigureView(figsize=(5.5, 4.5), margins=dict(left=0.15, right=0.95, top=0.93, bottom=0.36))
    view.tile(view.ax.xaxis)
    for eta in (200.0, 50.0, 200.0, 20.0):
        from dqlesson.control import closed_loop_position_control

        run = closed_loop_position_control(lesson_robot, 1.38841, closed_run.td, eta=eta)
        with view.update() as (ax,):
            drawing.plot_error(run, ax, robot=lesson_robot, ylim=(1e-6, 10))
        assert_same_picture(view.png(), from_scratch(view))
    assert view.backgrounds_drawn == 1  # one background; the time axis came from its tiles
    assert view.tiles_drawn == 3  # 0 … 0.1 s, 0 … 0.5 s (cached when it came back), 0 … 2 s


def test_the_panels_show_what_their_figures_hold(drive):
    """Every cached background and tile is the one for what the figure now shows."""
    panels = [(widgets.closed_loop_panel(), [dict(eta=50.0), dict(tx=2.0, ty=2.0), dict(eta=800.0)]),
              (widgets.open_loop_panel(), [dict(vx=-2.0), dict(theta1=1.0)]),
              (widgets.ikm_panel(), [dict(tx=0.5), dict(ty=-0.9)]),
              (widgets.idkm_panel(), [dict(theta1=0.3), dict(vx=0.9)]),
              (widgets.redundancy_panel(), [dict(theta1=-0.5)])]
    for panel, steps in panels:
        for values in steps:
            drive(panel, **values)
            for image, view in zip(panel.images, panel.views):
                assert_same_picture(bytes(image.value), from_scratch(view))


def test_close_frees_the_figure():
    view = drawing.FigureView()
    view.png()
    view.close()
    assert view.figure is None and not view._backgrounds and not view._tiles


# ---------------------------------------------------------------------- readable when projected
#: JupyterLab's text size [px] (--jp-content-font-size1): a panel's text is at least this.
NOTEBOOK_TEXT_PX = 14


def texts_in_pixels(view):
    """(text, height in px) of every visible, non-empty text a view's figure draws, tick labels included."""
    from matplotlib.text import Text

    view.png()
    dpi = view.figure.dpi
    return [(t.get_text(), t.get_fontsize() * dpi / 72) for t in view.figure.findobj(Text)
            if t.get_visible() and t.get_text().strip() and t.figure is not None]


@pytest.mark.parametrize("make", ["fkm_panel", "ikm_panel", "dkm_panel", "idkm_panel", "open_loop_panel",
                                  "closed_loop_panel", "singularity_panel", "redundancy_panel"])
def test_every_text_of_a_panel_is_at_least_the_notebooks_size(make):
    panel = getattr(widgets, make)()
    for view in panel.views:
        small = [(text, round(px, 1)) for text, px in texts_in_pixels(view) if px < NOTEBOOK_TEXT_PX]
        assert small == [], small
        ticks = [label for ax in view.figure.axes for label in ax.get_xticklabels() + ax.get_yticklabels()]
        assert ticks and all(t.get_fontsize() * view.figure.dpi / 72 >= NOTEBOOK_TEXT_PX for t in ticks)


def test_one_scale_makes_every_panel_larger_pictures_and_text_alike():
    before = widgets.closed_loop_panel()
    previous = widgets.set_scale(1.5)
    try:
        scaled = widgets.closed_loop_panel()
    finally:
        widgets.set_scale(previous)
    for small, large in zip(before.images, scaled.images):
        width = lambda image: PIL.Image.open(io.BytesIO(bytes(image.value))).width  # noqa: E731
        assert width(large) == pytest.approx(1.5 * width(small), abs=2)
    assert min(px for _, px in texts_in_pixels(scaled.views[1])) >= 1.5 * NOTEBOOK_TEXT_PX
    with pytest.raises(ValueError, match=r"scale is a number in \[0.5, 4\]"):
        widgets.set_scale(0)


def test_the_scale_comes_from_the_environment_too():
    code = "from dqlesson import widgets; print(widgets.get_scale(), widgets.closed_loop_panel().views[0].dpi)"
    env = {**__import__("os").environ, "DQLESSON_SCALE": "1.5"}
    assert subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env,
                          check=True).stdout == "1.5 150.0\n"
    env["DQLESSON_SCALE"] = "huge"
    failed = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env)
    assert failed.returncode != 0 and "DQLESSON_SCALE = 'huge'" in failed.stderr


def test_every_plot_function_takes_its_data_then_ax_then_keywords():
    import inspect

    for name in drawing.__all__:
        if not name.startswith("plot_"):
            continue
        parameters = list(inspect.signature(getattr(drawing, name)).parameters.values())
        names = [p.name for p in parameters]
        assert "ax" in names and "axes" not in names, name
        ax = names.index("ax")
        assert parameters[ax].default is None and ax > 0, name  # the data come first
        assert all(p.kind is p.KEYWORD_ONLY for p in parameters[ax + 1:]), name
