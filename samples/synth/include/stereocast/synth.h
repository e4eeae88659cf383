// Synthetic scenes with exact generalized disparity: the ground truth of stereocast's tests.
//
// An analytic ray caster of textured primitives (rectangles in any orientation, oriented
// boxes, spheres). For a View (C, P = [U | V | O]) it renders, at every pixel centre (x, y),
// the nearest hit X = C + t·d of the ray d = view.ray(x, y) and stores
//
//     colour(x, y) = the surface colour at X,     δ(x, y) = 1 / t    (spec/conventions.md,
//     "Generalized disparity δ")
//
// so view.point_at(x, y, δ) gives X back (to float precision of δ). A ray that hits nothing
// sees a point at infinity: δ = 0 and the scene's constant sky colour.
//
// Colours are solid (3D) textures evaluated at X, shaded by a fixed light with a two-sided
// Lambert term: they depend only on the surface point, never on the view, so every view
// sees a point in the same colour. Textures are sums of sinusoids (band-limited): in the
// named scenes, seen from the default rig at 480 px width, no texture component has a
// period below about 4 px except on surfaces seen at grazing angles (edge-on faces, a
// sphere's limb), so tests that resample renderings measure resampling error, not
// aliasing. resolved_pixels marks where the bound holds (over 90% of each rig view).
// Everything is deterministic: textures are built from per-surface seeds, there is no
// global state, and all functions only read their arguments (safe to call concurrently).
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "stereocast/camera.h"
#include "stereocast/geometry.h"
#include "stereocast/image.h"
#include "stereocast/status.h"

namespace stereocast::synth {

// Linear RGB, each channel nominally in [0, 1] (clamped when written to 8 bits).
struct Colour {
  double r = 0, g = 0, b = 0;
};

// ---- Primitives -------------------------------------------------------------------------

// A finite, two-sided rectangle: the points centre + a·axis_u + b·axis_v with |a| <= half_u
// and |b| <= half_v. axis_u and axis_v must be unit length and orthogonal (the caller's
// duty; make_rectangle guarantees it).
struct Rectangle {
  Vec3 centre;
  Vec3 axis_u{1, 0, 0}, axis_v{0, 1, 0};
  double half_u = 1, half_v = 1;
};

// A solid box: centre + axes · p with |p_i| <= half_extent_i, where the columns of `axes`
// are the box's own unit axes in world coordinates (a rotation matrix).
struct Box {
  Vec3 centre;
  Mat3 axes = Mat3::identity();
  Vec3 half_extent{1, 1, 1};
};

struct Sphere {
  Vec3 centre;
  double radius = 1;
};

using Shape = std::variant<Rectangle, Box, Sphere>;

// The rotation by `angle_rad` about `axis` (any non-zero length; right-handed).
Mat3 rotation(const Vec3& axis, double angle_rad);
// A rectangle of size (2·half_u) x (2·half_v) whose axes are the rotated x and y axes.
Rectangle make_rectangle(const Vec3& centre, const Mat3& orientation, double half_u, double half_v);
// The box with opposite corners `low` and `high` (low < high componentwise), axis-aligned.
Box axis_aligned_box(const Vec3& low, const Vec3& high);

// ---- Textures ---------------------------------------------------------------------------

// One sinusoid of a solid texture: adds amplitude · sin(2π · frequency·X + phase) to each
// channel (amplitude per channel, so waves carry colour). |frequency| = 1 / wavelength.
struct Wave {
  Vec3 frequency;
  double phase = 0;
  Colour amplitude;
};

struct SolidTexture {
  Colour base;
  std::vector<Wave> waves;
};

// How to build a texture. The waves' wavelengths are log-spaced over
// [shortest_wavelength, longest_wavelength] (scene units), their directions drawn from
// `seed`; `stretch` scales the wavelength along each world axis (1 = isotropic), for
// surfaces seen at grazing angles. `contrast` is the standard deviation of each channel
// about `base`, in [0, 1] units, for a generic point.
struct TextureSpec {
  std::uint64_t seed = 1;
  Colour base{0.5, 0.5, 0.5};
  double shortest_wavelength = 0.2;
  double longest_wavelength = 4.0;
  Vec3 stretch{1, 1, 1};
  double contrast = 0.13;
  int wave_count = 16;
};

// Same spec, same texture (no global state). Every wave's wavelength along any direction
// is >= shortest_wavelength · min(stretch).
SolidTexture make_texture(const TextureSpec& spec);
// The unshaded texture colour at world point X (not clamped).
Colour evaluate(const SolidTexture& texture, const Vec3& X);

// A photograph on a surface, for image statistics like the world's (the sinusoids above are
// smoother than any photograph, so they understate bit rates). The surface point X with unit
// normal n is expressed in a frame attached to the surface, p = axesᵀ·(X − origin), and
// projected along the frame axis nearest to n (each face of a box shows the photo
// undistorted); the projected coordinates divided by `texel` are photo pixel coordinates
// relative to the photo's centre.
// The photo is tiled, mirrored at its edges so that tiles meet without seams, and sampled
// bilinearly. The colour is a function of the surface point alone, as for solid textures.
struct PhotoTexture {
  std::shared_ptr<const Image> image;  // 8-bit RGB, not empty; shared by copies of the scene
  Vec3 origin;
  Mat3 axes = Mat3::identity();  // a rotation: columns are the frame's axes in the world
  double texel = 0.01;           // scene units per photo pixel, > 0
};

// The unshaded photo colour at surface point X with unit normal `normal`, in [0, 1].
Colour evaluate(const PhotoTexture& photo, const Vec3& X, const Vec3& normal);

// ---- Scenes -----------------------------------------------------------------------------

struct Surface {
  Shape shape;
  SolidTexture texture;
  // When set, the surface shows the photo instead of `texture` (resolved_pixels then marks
  // none of it: a photograph has no band limit to check).
  std::optional<PhotoTexture> photo{};
};

struct Scene {
  std::string name;
  std::vector<Surface> surfaces;
  Colour sky{0.55, 0.68, 0.85};    // seen by rays that hit nothing (δ = 0)
  Vec3 light_direction{0, -1, 0};  // unit, from the surface toward the light
  // Default rig: distance between the two centres. Hyper-stereo: with the default placement
  // (median depth ~8 on the screen plane, 0.6 m away) one unit becomes ~75 mm, wider than the eyes.
  double baseline = 1.0;
};

// The names make_scene accepts, in a fixed order: "boxes", "slanted", "occluders".
std::vector<std::string> scene_names();
// A named scene (deterministic: the same name always gives the same scene). All of them
// have a textured background that fills the default rig's views, and content at depths
// from about 3.2 to 12.3 scene units in front of the default rig (a range of 3.5:1 or
// more). An unknown name fails with kInvalidArgument and a message listing the valid names.
Result<Scene> make_scene(std::string_view name);

// A reference stereo pair: two pinhole cameras (View::pinhole, focal = width, principal
// point at the image centre, R = I: looking along +z, x right, y down), left at the origin
// and right at (scene.baseline, 0, 0). So P = K⁻¹, δ = 1/Z, and classic disparity is
// D = width · baseline · δ pixels (about 40..150 px for the named scenes at 480 px width).
struct Rig {
  View left, right;
};
// Preconditions (asserted): width > 0, height > 0.
Rig default_rig(const Scene& scene, int width, int height);

// ---- Ray casting and rendering ----------------------------------------------------------

struct Hit {
  double t = 0;      // X = origin + t · dir, t > 0
  Vec3 point;        // X
  Vec3 normal;       // unit outward normal at X (for a rectangle: cross(axis_u, axis_v))
  int surface = -1;  // index into scene.surfaces
};

// The nearest hit with 0 < t < t_max along origin + t·dir (dir need not be unit length;
// t is in units of dir), or nothing. A ray starting inside a box hits its far side.
std::optional<Hit> intersect(const Scene& scene, const Vec3& origin, const Vec3& dir,
                             double t_max = std::numeric_limits<double>::infinity());

// The shaded colour of the scene at a hit: texture (or photo) · (ambient + diffuse·|n·light|).
// Depends only on the point and surface, never on the ray.
Colour shade(const Scene& scene, const Hit& hit);

struct Rendering {
  Image colour;        // view's size, 3 channels (RGB), 8 bits
  DeltaMap delta;      // exact δ = 1/t at pixel centres; 0 where the ray hits nothing
  Plane<int> surface;  // index into scene.surfaces of the surface seen, -1 for sky
};

// Renders every pixel centre of `view` (no anti-aliasing: point samples of band-limited
// textures). 480x360 costs about 35 ms of CPU time in an optimised build, spread over up
// to 8 threads (std::thread::hardware_concurrency).
Rendering render(const Scene& scene, const View& view);

// What render() would show if the surface each pixel sees were not there: the next surface
// along the pixel's ray other than the visible one (past its own far side), as an occlusion
// layer would hold it. δ NaN (and colour 0, surface -1) where the ray meets nothing more.
// The truth that evaluations judge occlusion layers against; never an encoder's input.
Rendering render_behind(const Scene& scene, const View& view);

// For each pixel of `desired` (the mask has its size): 1 when what that pixel sees is also
// seen by `reference`, else 0. A surface point X is seen by `reference` when it lies in
// front of it, projects inside its image, [-0.5, w - 0.5) x [-0.5, h - 0.5), and the ray
// from reference's centre toward X hits nothing nearer than X (within a relative tolerance
// of 1e-6 on the hit distance). A sky pixel (a point at infinity along d) counts as seen
// when its direction projects inside reference's image and reference's ray along it also
// hits nothing. These are the pixels a warp of `reference` could reproduce. Costs about
// two thirds of a render (two rays per pixel, no texturing).
Mask visible_from(const Scene& scene, const View& desired, const View& reference);

// 1 where `rendering` (of `view`) is an alias-free sample of a smooth signal: the pixel and
// its 8 neighbours see one surface, and no texture wave of it advances more than a quarter
// cycle to any of the 4 direct neighbours (every period spans >= 4 px there). 0 on the
// image border, on sky, along silhouettes, on photo surfaces and on surfaces seen at grazing
// angles. Resampling tests should measure error here. Precondition: `rendering` is render(scene,
// view).
Mask resolved_pixels(const Scene& scene, const View& view, const Rendering& rendering);

}  // namespace stereocast::synth
