"""Off-screen pyvista renders: meridian slices coloured by a field, revolved 3D views of the cells.

No ParaView and no display are needed. On Linux without a ``DISPLAY`` the
render window is VTK's OSMesa one (software OpenGL from Debian's
``libosmesa6``, which setup.sh installs): VTK's default would first try X and
print a warning before falling back. With a display (a laptop), VTK picks its
usual hardware window, still off-screen. A user's own
``VTK_DEFAULT_OPENGL_WINDOW`` is left alone.

The slice is the wedge's front plane unrolled into (x, r) and mirrored to −r,
so it reads as a section through the capillary; the membrane's outer contour
and the capillary wall are drawn over it, and optionally arrows (a vector field of the meridian
plane, such as the O₂ flux); where its field is NaN a polygon is grey. The 3D view revolves each cell's
outer contour about the axis, in :data:`MEMBRANE_RGB`, inside the back half of
the capillary wall.
"""

from __future__ import annotations

import os
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..foam.fields import read_internal_field
from ..mesh.measure import PolyMesh
from .case_mesh import front_faces, meridian_coordinates

#: the membrane's colour in the 3D views (a test looks for it in the pixels)
MEMBRANE_RGB = (200, 30, 45)
WALL_RGB = (150, 170, 195)
BACKGROUND = "white"
#: where a slice's field is undefined (SO₂ outside the cytosol)
NAN_COLOUR = "lightgrey"
SLICE_WINDOW = (1400, 620)
VIEW_WINDOW = (1200, 700)


def _choose_render_window() -> None:
    if sys.platform.startswith("linux") and not os.environ.get("DISPLAY") and not os.environ.get("WAYLAND_DISPLAY"):
        os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkOSOpenGLRenderWindow")


def _plotter(window_size: tuple[int, int]):
    _choose_render_window()
    import pyvista as pv

    plotter = pv.Plotter(off_screen=True, window_size=list(window_size), lighting="none")
    plotter.set_background(BACKGROUND)
    # A headlight: shading that depends only on the view, the same on every machine
    plotter.add_light(pv.Light(light_type="headlight", intensity=1.0))
    return plotter


# -- meridian slices ---------------------------------------------------------------


@dataclass
class MeridianSlice:
    """Cells of the front plane in (x, r, 0), mirrored to −r, with cell fields."""

    points: np.ndarray  # (2P, 3)
    polygons: list[np.ndarray]  # point labels per polygon, upper half then mirrored
    fields: dict[str, np.ndarray]  # per polygon

    def within(self, x_min_m: float, x_max_m: float) -> "MeridianSlice":
        """The polygons whose centre lies in [x_min, x_max]: the neighbourhood of the cells in a long
        window, so the colour scale shows what happens there."""
        keep = [i for i, p in enumerate(self.polygons) if x_min_m <= self.points[p, 0].mean() <= x_max_m]
        return MeridianSlice(self.points, [self.polygons[i] for i in keep],
                             {name: values[keep] for name, values in self.fields.items()})

    def polydata(self):
        import pyvista as pv

        faces = np.concatenate([np.concatenate([[len(p)], p]) for p in self.polygons]).astype(np.int64)
        mesh = pv.PolyData(self.points, faces=faces)
        for name, values in self.fields.items():
            mesh.cell_data[name] = values
        return mesh


def meridian_section(mesh: PolyMesh, cell_fields: dict[str, np.ndarray]) -> MeridianSlice:
    """The front plane of ``mesh`` carrying ``cell_fields`` (name -> one value per mesh cell)."""
    owners, polygons = front_faces(mesh)
    xr = meridian_coordinates(mesh.points)
    n_points = len(xr)
    upper = np.column_stack([xr, np.zeros(n_points)])
    lower = upper * np.array([1.0, -1.0, 1.0])
    # The mirrored polygons keep their orientation reversed so both halves face +z
    mirrored = [p[::-1] + n_points for p in polygons]
    fields = {name: np.concatenate([values[owners]] * 2) for name, values in cell_fields.items()}
    return MeridianSlice(np.vstack([upper, lower]), list(polygons) + mirrored, fields)


def meridian_slice(mesh: PolyMesh, time_dir: Path) -> MeridianSlice:
    """The front plane of ``mesh`` with pressure [Pa] and velocity magnitude [m/s] read from ``time_dir``."""
    pressure = read_internal_field(time_dir / "p", mesh.n_cells)
    velocity = read_internal_field(time_dir / "U", mesh.n_cells)
    return meridian_section(mesh, {"pressure [Pa]": pressure,
                                   "velocity magnitude [m/s]": np.linalg.norm(velocity, axis=1)})


@dataclass
class Arrows:
    """Vectors at points of the meridian plane, (x, r) both, SI; drawn on both halves of a slice."""

    position_xr_m: np.ndarray  # (n, 2)
    vector_xr: np.ndarray  # (n, 2), any unit
    longest_m: float  # drawn length of the largest vector [m]; the others in proportion

    def mirrored(self) -> "Arrows":
        """Both halves: (x, r) and (x, −r), the radial component flipped with the half."""
        flip = np.array([1.0, -1.0])
        return Arrows(np.vstack([self.position_xr_m, self.position_xr_m * flip]),
                      np.vstack([self.vector_xr, self.vector_xr * flip]), self.longest_m)


def _arrow_glyphs(arrows: Arrows, scale: float):
    import pyvista as pv

    both = arrows.mirrored()
    magnitude = np.linalg.norm(both.vector_xr, axis=1)
    longest = arrows.longest_m * scale
    # Above the slice by more than an arrow's thickness, so the slice hides no part of it
    points = np.column_stack([both.position_xr_m * scale, np.full(len(magnitude), longest)])
    cloud = pv.PolyData(points)
    cloud["vector"] = np.column_stack([both.vector_xr, np.zeros(len(magnitude))])
    return cloud.glyph(orient="vector", scale="vector", factor=longest / magnitude.max(),
                       geom=pv.Arrow(tip_length=0.35, tip_radius=0.12, shaft_radius=0.04))


def _polyline(xy: np.ndarray):
    import pyvista as pv

    pts = np.column_stack([xy, np.full(len(xy), 1e-9)])  # just above the slice
    return pv.lines_from_points(pts)


def render_meridian_slice(section: MeridianSlice, field: str, profiles: list[np.ndarray], out_png: Path,
                          wall_xr: np.ndarray | None = None, title: str = "", cmap: str = "viridis",
                          arrows: Arrows | None = None, bar_format: str = "%.3g") -> Path:
    """PNG of the slice coloured by ``field`` with the membrane contours (black), the wall (grey) and
    optionally ``arrows`` (black). Polygons where the field is NaN are drawn in :data:`NAN_COLOUR`."""
    plotter = _plotter(SLICE_WINDOW)
    # Drawing coordinates in µm keep VTK's picking and clipping ranges well scaled
    poly = section.polydata().scale(1e6, inplace=False)
    plotter.add_mesh(poly, scalars=field, cmap=cmap, show_edges=False, lighting=False, nan_color=NAN_COLOUR,
                     scalar_bar_args={"title": field, "vertical": False, "position_x": 0.25, "position_y": 0.03,
                                      "width": 0.5, "height": 0.08, "color": "black", "fmt": bar_format})
    for xr in profiles:
        for sign in (1, -1):
            plotter.add_mesh(_polyline(xr * np.array([1e6, sign * 1e6])), color="black", line_width=3,
                             lighting=False)
    if wall_xr is not None:
        for sign in (1, -1):
            plotter.add_mesh(_polyline(wall_xr * np.array([1e6, sign * 1e6])), color="grey", line_width=2,
                             lighting=False)
    if arrows is not None and len(arrows.vector_xr):
        plotter.add_mesh(_arrow_glyphs(arrows, 1e6), color="black", lighting=False)
    if title:
        plotter.add_text(title, position="upper_left", font_size=11, color="black")
    _frame_xy(plotter, poly.bounds, SLICE_WINDOW, margin=1.15)
    plotter.screenshot(str(out_png))
    plotter.close()
    return out_png


def _frame_xy(plotter, bounds, window_size: tuple[int, int], margin: float) -> None:
    """Orthographic view along −z that fits the x-y extent of ``bounds`` into the window."""
    x0, x1, y0, y1 = bounds[:4]
    cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
    aspect = window_size[0] / window_size[1]
    plotter.enable_parallel_projection()
    plotter.camera.position = (cx, cy, 1e3)
    plotter.camera.focal_point = (cx, cy, 0.0)
    plotter.camera.up = (0.0, 1.0, 0.0)
    # VTK's parallel scale is the half-height; the width must fit too; the
    # colour bar and title take the bottom and top eighth
    plotter.camera.parallel_scale = margin * max((y1 - y0) / 2 / 0.75, (x1 - x0) / 2 / aspect)
    plotter.reset_camera_clipping_range()


# -- revolved 3D views -------------------------------------------------------------------


def revolved_surface(xr: np.ndarray, n_theta: int = 96, theta_range: tuple[float, float] = (0.0, 2 * np.pi)):
    """The surface swept by a meridian contour (x, r) about the x axis, as a pyvista StructuredGrid."""
    import pyvista as pv

    theta = np.linspace(theta_range[0], theta_range[1], n_theta)
    x = np.repeat(xr[:, 0:1], n_theta, axis=1)
    y = xr[:, 1:2] * np.cos(theta)[None, :]
    z = xr[:, 1:2] * np.sin(theta)[None, :]
    return pv.StructuredGrid(x, y, z)


@dataclass(frozen=True)
class SideView:
    """An orthographic view along −z: world (x, y) maps linearly onto the image."""

    centre_x_m: float
    half_height_m: float  # world half-height of the image (VTK's parallel scale)


def render_cells(profiles: list[np.ndarray], out_png: Path, wall_xr: np.ndarray | None = None, title: str = "",
                 side_view: SideView | None = None, window_size: tuple[int, int] = VIEW_WINDOW) -> np.ndarray:
    """PNG of the revolved cells (and the back half of the wall); returns the RGB image.

    Without ``side_view`` the camera looks obliquely at the cells; with one, the
    view is orthographic along −z with the given centre and scale, so that
    pixels map to known positions (what the render test relies on).
    """
    plotter = _plotter(window_size)
    scale = 1e6  # draw in µm
    for xr in profiles:
        plotter.add_mesh(revolved_surface(xr * scale), color=MEMBRANE_RGB, smooth_shading=True, ambient=0.35,
                         diffuse=0.65, specular=0.0)
    if wall_xr is not None:
        # The half of the wall behind the cells (z < 0 from the side, away from the camera)
        wall = revolved_surface(wall_xr * scale, 64, (np.pi, 2 * np.pi))
        plotter.add_mesh(wall, color=WALL_RGB, opacity=0.35, smooth_shading=True, ambient=0.5, diffuse=0.5)
    if title:
        plotter.add_text(title, position="upper_left", font_size=11, color="black")
    if side_view is None:
        plotter.view_xy()
        plotter.camera.Azimuth(-35)
        plotter.camera.Elevation(25)
        plotter.reset_camera()
        plotter.camera.zoom(1.3)
    else:
        plotter.enable_parallel_projection()
        plotter.camera.position = (side_view.centre_x_m * scale, 0.0, 1e3)
        plotter.camera.focal_point = (side_view.centre_x_m * scale, 0.0, 0.0)
        plotter.camera.up = (0.0, 1.0, 0.0)
        plotter.camera.parallel_scale = side_view.half_height_m * scale
        plotter.reset_camera_clipping_range()
    image = plotter.screenshot(str(out_png), return_img=True)
    plotter.close()
    return np.asarray(image)[..., :3]


def membrane_coloured(image: np.ndarray) -> np.ndarray:
    """Boolean mask of pixels of the membrane's hue (red well above green and blue), any shading."""
    rgb = image[..., :3].astype(float)
    r, g, b = rgb[..., 0], rgb[..., 1], rgb[..., 2]
    return (r > 60) & (r > 2.0 * g) & (r > 2.0 * b)
