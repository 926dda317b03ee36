//! The backend-neutral figure description: a display list in world coordinates, a view that
//! maps world to pixels, and the layout of the chrome (title, axes, legend).
//!
//! Both renderers draw exactly this. All projection math lives here ([`View::project`],
//! [`View::clip_matrix`]) so that plotters and wgpu put every primitive on the same pixels.
//! It uses glam: `f64` matrices and vectors for the projection, `f32` ones for the GPU.

use glam::dcamera::rh::view::look_at_mat4;
use glam::{BVec3, DMat4, DVec3, DVec4, Mat4};

/// An sRGB colour with straight (not premultiplied) alpha, each channel 0–255.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Rgba(pub u8, pub u8, pub u8, pub u8);

impl Rgba {
    /// Opaque colour from a `0xRRGGBB` literal.
    pub const fn hex(rgb: u32) -> Rgba {
        Rgba((rgb >> 16) as u8, (rgb >> 8) as u8, rgb as u8, 255)
    }
    /// The same colour with another alpha.
    pub const fn alpha(self, a: u8) -> Rgba {
        Rgba(self.0, self.1, self.2, a)
    }
    /// The colour scaled toward black by `f` (0 black, 1 unchanged), alpha kept.
    pub fn darker(self, f: f64) -> Rgba {
        let s = |c: u8| (f64::from(c) * f.clamp(0.0, 1.0)).round() as u8;
        Rgba(s(self.0), s(self.1), s(self.2), self.3)
    }
    /// Channels as floats in 0–1.
    pub fn to_f32(self) -> [f32; 4] {
        [self.0, self.1, self.2, self.3].map(|c| c as f32 / 255.0)
    }
}

/// A point in world coordinates (millimetres); 2D figures use `z = 0`.
pub type P3 = [f64; 3];

/// Marker shapes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MarkerShape {
    /// Filled disc.
    Circle,
    /// Filled square.
    Square,
}

/// One drawable primitive. Sizes in pixels are already multiplied by the figure's scale.
#[derive(Debug, Clone, PartialEq)]
pub enum Item {
    /// Independent line segments of one style (the search tree's edges).
    Segments {
        /// Segment end points.
        segments: Vec<(P3, P3)>,
        /// Colour.
        color: Rgba,
        /// Line width in pixels.
        width_px: f32,
    },
    /// A connected polyline (a path).
    Polyline {
        /// Vertices.
        points: Vec<P3>,
        /// Colour.
        color: Rgba,
        /// Line width in pixels.
        width_px: f32,
    },
    /// Markers of one style at world points (pixel-sized, always facing the viewer).
    Markers {
        /// Positions.
        points: Vec<P3>,
        /// Fill colour.
        color: Rgba,
        /// Diameter / side in pixels.
        size_px: f32,
        /// Shape.
        shape: MarkerShape,
        /// Outline colour (1.5 px × scale).
        outline: Option<Rgba>,
    },
    /// 2D filled disc (a circle obstacle), exact at any zoom.
    Disc {
        /// Centre (z ignored).
        center: P3,
        /// Radius in world units.
        radius: f64,
        /// Fill.
        fill: Rgba,
        /// Outline colour.
        stroke: Rgba,
    },
    /// 2D filled axis-aligned rectangle (a box obstacle).
    Rect {
        /// Lower corner (z ignored).
        min: P3,
        /// Upper corner.
        max: P3,
        /// Fill.
        fill: Rgba,
        /// Outline colour.
        stroke: Rgba,
    },
    /// 2D filled rectangle turned by `angle` (radians, counter-clockwise) about its centre
    /// (a rotated box obstacle).
    OrientedRect {
        /// Centre (z ignored).
        center: P3,
        /// Half the sides along the rectangle's own axes.
        half: [f64; 2],
        /// Turn about the centre, radians.
        angle: f64,
        /// Fill.
        fill: Rgba,
        /// Outline colour.
        stroke: Rgba,
    },
    /// 3D shaded convex solid in its own frame (a rotated box or a cylinder), drawn as its
    /// flat-shaded faces ([`super::solid::Solid::faces`]).
    Solid {
        /// The solid.
        solid: super::solid::Solid,
        /// Base colour before shading.
        color: Rgba,
    },
    /// 3D shaded sphere.
    Sphere {
        /// Centre.
        center: P3,
        /// Radius in world units.
        radius: f64,
        /// Base colour before shading.
        color: Rgba,
    },
    /// 2D raster layer (an occupancy grid), drawn texel for texel.
    Image(super::raster::Raster),
    /// 3D shaded capsule: the points within `radius` of the segment `a`–`b` (a cylinder
    /// with two hemispherical caps; a ball when `a == b`), e.g. one link piece of an arm.
    /// Opaque capsules hide what lies behind them (lines and markers included); translucent
    /// ones are drawn once over what lies behind, so a ghosted arm shows through. Seen from
    /// +z in a 2D figure.
    Capsule {
        /// Segment start (centre of the first cap).
        a: P3,
        /// Segment end (centre of the second cap).
        b: P3,
        /// Radius in world units.
        radius: f64,
        /// Base colour before shading; its alpha is the capsule's opacity.
        color: Rgba,
    },
    /// 3D shaded axis-aligned box.
    Cuboid {
        /// Lower corner.
        min: P3,
        /// Upper corner.
        max: P3,
        /// Base colour before shading.
        color: Rgba,
    },
}

/// A legend entry.
#[derive(Debug, Clone, PartialEq)]
pub struct LegendEntry {
    /// Text.
    pub label: String,
    /// What the swatch looks like.
    pub swatch: Swatch,
}

/// Legend swatch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Swatch {
    /// A line of this colour and width.
    Line(Rgba, f32),
    /// A dashed line of this colour and width (the reference path).
    Dashed(Rgba, f32),
    /// A marker.
    Marker(Rgba, MarkerShape),
    /// A filled area.
    Fill(Rgba),
}

/// Pixel rectangle `[x0, y0, x1, y1)`, y down.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PixelRect {
    /// Left.
    pub x0: f64,
    /// Top.
    pub y0: f64,
    /// Right.
    pub x1: f64,
    /// Bottom.
    pub y1: f64,
}

impl PixelRect {
    /// Width in pixels.
    pub fn width(&self) -> f64 {
        self.x1 - self.x0
    }
    /// Height in pixels.
    pub fn height(&self) -> f64 {
        self.y1 - self.y0
    }
}

/// Directional light for 3D shading: unit vector toward the light, and ambient share.
pub const LIGHT_DIR: [f64; 3] = [0.5, -0.4, 0.75];
/// Ambient share of the shading (the rest is Lambertian).
pub const AMBIENT: f64 = 0.35;

/// [`LIGHT_DIR`] as a unit vector.
pub fn light_dir() -> DVec3 {
    DVec3::from(LIGHT_DIR).normalize()
}

/// Lambert + ambient shade factor in 0–1 for a world-space unit normal.
pub fn shade(normal: [f64; 3]) -> f64 {
    AMBIENT + (1.0 - AMBIENT) * DVec3::from(normal).dot(light_dir()).max(0.0)
}

/// How world coordinates map to pixels.
#[derive(Debug, Clone, PartialEq)]
pub enum View {
    /// Orthographic 2D map view with equal scale on both axes.
    Ortho2 {
        /// World x range shown.
        x: (f64, f64),
        /// World y range shown, bottom to top of the plot area (reversed for a y-down view).
        y: (f64, f64),
        /// Where the plot area is in the image.
        area: PixelRect,
    },
    /// Perspective 3D view of a bounding box.
    Perspective {
        /// World bounds shown (wireframe drawn by the chrome).
        bounds: (P3, P3),
        /// World → pixel transform (homogeneous, perspective divide after).
        world_to_pixel: DMat4,
        /// Eye position in world coordinates (for depth sorting and face culling).
        eye: P3,
        /// Nearest and farthest eye distance of the bounds, for the depth range.
        depth_range: (f64, f64),
        /// Where the plot area is in the image.
        area: PixelRect,
    },
}

/// A matrix written row by row (the way the maths reads), stored column-major by glam.
fn from_rows(rows: [[f64; 4]; 4]) -> DMat4 {
    DMat4::from_cols_array_2d(&rows).transpose()
}

impl View {
    /// The plot area in pixels.
    pub fn area(&self) -> PixelRect {
        match self {
            View::Ortho2 { area, .. } | View::Perspective { area, .. } => *area,
        }
    }

    /// Pixel x, pixel y (y down) and depth in 0–1 (0 nearest; constant 0.5 in 2D).
    pub fn project(&self, p: P3) -> [f64; 3] {
        match self {
            View::Ortho2 { x, y, area } => [
                area.x0 + (p[0] - x.0) / (x.1 - x.0) * area.width(),
                area.y1 - (p[1] - y.0) / (y.1 - y.0) * area.height(),
                0.5,
            ],
            View::Perspective {
                world_to_pixel,
                eye,
                depth_range,
                ..
            } => {
                let h = *world_to_pixel * DVec3::from(p).extend(1.0);
                let d = DVec3::from(p).distance(DVec3::from(*eye));
                let depth = ((d - depth_range.0) / (depth_range.1 - depth_range.0)).clamp(0.0, 1.0);
                [h.x / h.w, h.y / h.w, depth]
            }
        }
    }

    /// Pixels per world unit at a point (for sizing discs and spheres).
    pub fn pixels_per_unit(&self, p: P3) -> f64 {
        match self {
            View::Ortho2 { x, area, .. } => area.width() / (x.1 - x.0),
            View::Perspective { eye, .. } => {
                // Project a small offset perpendicular to the view ray.
                let p = DVec3::from(p);
                let to = p - DVec3::from(*eye);
                let side = to.cross(DVec3::Z).try_normalize().unwrap_or(DVec3::X);
                let (a, b) = (
                    self.project(p.to_array()),
                    self.project((p + side).to_array()),
                );
                ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt()
            }
        }
    }

    /// World → clip-space matrix for an image of `width × height` pixels, for the GPU:
    /// after the perspective divide, NDC x/y land on the pixels of [`View::project`], and
    /// NDC z is a monotonic depth (near 0, far 1).
    pub fn clip_matrix(&self, width: u32, height: u32) -> Mat4 {
        let (w, h) = (f64::from(width), f64::from(height));
        // pixel → NDC: x_ndc = 2x/w − 1, y_ndc = 1 − 2y/h.
        let pix_to_ndc = from_rows([
            [2.0 / w, 0.0, 0.0, -1.0],
            [0.0, -2.0 / h, 0.0, 1.0],
            [0.0, 0.0, 1.0, 0.0],
            [0.0, 0.0, 0.0, 1.0],
        ]);
        let m = match self {
            View::Ortho2 { .. } => {
                let o = self.project([0.0, 0.0, 0.0]);
                let ex = self.project([1.0, 0.0, 0.0]);
                let ey = self.project([0.0, 1.0, 0.0]);
                let to_pixel = from_rows([
                    [ex[0] - o[0], ey[0] - o[0], 0.0, o[0]],
                    [ex[1] - o[1], ey[1] - o[1], 0.0, o[1]],
                    [0.0, 0.0, 0.0, 0.5],
                    [0.0, 0.0, 0.0, 1.0],
                ]);
                pix_to_ndc * to_pixel
            }
            View::Perspective {
                world_to_pixel,
                depth_range,
                ..
            } => {
                // world_to_pixel's last row carries view-space depth z_v (w = z_v); row 2 is
                // replaced by a·row3 + b so that z/w = a + b/z_v rises from 0 at n to 1 at f.
                let (n, f) = (depth_range.0 * 0.5, depth_range.1 * 1.5);
                let a = f / (f - n);
                let b = -f * n / (f - n);
                let mut rows = world_to_pixel.transpose();
                rows.z_axis = rows.w_axis * a + DVec4::new(0.0, 0.0, 0.0, b);
                pix_to_ndc * rows.transpose()
            }
        };
        m.as_mat4()
    }
}

/// A complete figure: image size, view, display list (in draw order) and chrome.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// File stem, e.g. `paper-2d-rrt`.
    pub name: String,
    /// Title at the top.
    pub title: String,
    /// Subtitle under the title (run, seed, metrics).
    pub subtitle: String,
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
    /// Scale factor for text and line widths (1 at 1600×1200).
    pub scale: f64,
    /// World → pixel mapping.
    pub view: View,
    /// Primitives in draw order (obstacles, tree, paths, markers).
    pub items: Vec<Item>,
    /// Legend entries, drawn outside the plot area.
    pub legend: Vec<LegendEntry>,
    /// Axis labels: x, y and (3D) z.
    pub axis_labels: [String; 3],
    /// Where the legend box goes.
    pub legend_area: PixelRect,
    /// At a print size, the text size in pixels (8 pt at the figure's dpi): every label,
    /// tick and legend entry is drawn at it, the title a quarter larger. `None` on screens,
    /// where text sizes follow [`Figure::scale`].
    pub font_px: Option<f64>,
}

impl Figure {
    /// A figure of `items` alone: no title, legend or axis labels, scale 1, the legend area
    /// the view's plot area (for tests, benchmarks and hand-made figures).
    pub fn bare(name: &str, width: u32, height: u32, view: View, items: Vec<Item>) -> Figure {
        Figure {
            name: name.into(),
            title: String::new(),
            subtitle: String::new(),
            width,
            height,
            scale: 1.0,
            legend_area: view.area(),
            view,
            items,
            legend: vec![],
            axis_labels: Default::default(),
            font_px: None,
        }
    }

    /// Whether this is a 3D figure.
    pub fn is_3d(&self) -> bool {
        matches!(self.view, View::Perspective { .. })
    }
}

/// Builds a perspective view of `bounds` seen from azimuth/elevation (degrees) at
/// `distance` × the bounds' diagonal, fitted into `area` keeping the aspect ratio.
pub fn perspective_view(
    bounds: (P3, P3),
    azimuth: f64,
    elevation: f64,
    distance: f64,
    area: PixelRect,
) -> View {
    let (lo, hi) = (DVec3::from(bounds.0), DVec3::from(bounds.1));
    let center = (lo + hi) * 0.5;
    let diag = lo.distance(hi);
    let (az, el) = (azimuth.to_radians(), elevation.to_radians());
    let dir = DVec3::new(el.cos() * az.cos(), el.cos() * az.sin(), el.sin());
    let eye = center + dir * (distance * diag);
    let view = look_at_mat4(eye, center, DVec3::Z);
    // A unit-focal perspective: x_p = x_v / −z_v, y_p = y_v / −z_v, w = −z_v.
    let proj = from_rows([
        [1.0, 0.0, 0.0, 0.0],
        [0.0, 1.0, 0.0, 0.0],
        [0.0, 0.0, 0.0, 1.0],
        [0.0, 0.0, -1.0, 0.0],
    ]);
    let pv = proj * view;
    // Fit the projected corners into the area.
    let (mut xmin, mut xmax, mut ymin, mut ymax) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    let (mut dmin, mut dmax) = (f64::MAX, f64::MIN);
    for i in 0..8 {
        let c = DVec3::select(BVec3::new(i & 1 != 0, i & 2 != 0, i & 4 != 0), hi, lo);
        let h = pv * c.extend(1.0);
        let (x, y) = (h.x / h.w, h.y / h.w);
        xmin = xmin.min(x);
        xmax = xmax.max(x);
        ymin = ymin.min(y);
        ymax = ymax.max(y);
        let d = c.distance(eye);
        dmin = dmin.min(d);
        dmax = dmax.max(d);
    }
    let s = (area.width() / (xmax - xmin)).min(area.height() / (ymax - ymin));
    let cx = 0.5 * (area.x0 + area.x1) - s * 0.5 * (xmin + xmax);
    let cy = 0.5 * (area.y0 + area.y1) + s * 0.5 * (ymin + ymax);
    // pixel x = s·x_p + cx, pixel y = −s·y_p + cy (y down), folded into the homogeneous map.
    let fit = from_rows([
        [s, 0.0, 0.0, cx],
        [0.0, -s, 0.0, cy],
        [0.0, 0.0, 1.0, 0.0],
        [0.0, 0.0, 0.0, 1.0],
    ]);
    View::Perspective {
        bounds,
        world_to_pixel: fit * pv,
        eye: eye.to_array(),
        depth_range: (dmin, dmax),
        area,
    }
}
