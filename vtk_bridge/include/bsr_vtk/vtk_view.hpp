#pragma once
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <vtkRenderer.h>
#include <vtkSmartPointer.h>

#include "bsr/clip_polygon.hpp"
#include "bsr/frame.hpp"
#include "bsr/substance.hpp"
#include "bsr/view.hpp"
#include "bsr/volume.hpp"

namespace bsr::vtk {

// The comparison methods VTK renders the same scene with.
enum class VtkMethod {
  RaycastCpu,  // vtkFixedPointVolumeRayCastMapper
  RaycastGpu,  // vtkGPUVolumeRayCastMapper
  Surface,     // vtkDiscreteFlyingEdges3D (or discrete marching cubes) per substance
};

// What a ray cast shows: the label map with each substance's colour and opacity, or the
// intensity volume by the second seed's blend modes.
enum class Blend { Labels, Composite, MaximumIntensity, Average };

const char* to_string(VtkMethod method);
const char* to_string(Blend blend);
// Throws bsr::Error naming the text.
VtkMethod parse_vtk_method(const std::string& text);
Blend parse_blend(const std::string& text);

struct VtkViewOptions {
  VtkMethod method = VtkMethod::RaycastCpu;
  Blend blend = Blend::Labels;
  double sample_distance_voxels = 0.5;  // ray step, in units of the smallest spacing
  bool linear_interpolation = false;    // labels are nearest by nature; intensities may blend
  bool marching_cubes = false;          // Surface: vtkDiscreteMarchingCubes, not flying edges
  int smoothing_iterations = 20;        // Surface: vtkWindowedSincPolyDataFilter when > 0
  // Every substance flat, unlit and opaque in a colour that encodes its index, so the frame's
  // frontmost substance can be read back from its pixels (agreement tests, bench).
  bool identity_colours = false;
  // Ray cast: let the mapper coarsen its sampling while the user interacts (VTK's own level
  // of detail, driven by the interactor's desired update rate), full quality when still.
  // Off for every measurement; on in the window, where a CPU ray cast would otherwise hold
  // the interaction back.
  bool adaptive_sampling = false;
};

// One VTK view of a BSR scene: a vtkRenderer whose camera, clip plane and substance
// properties follow BSR's, so the same scene is compared on the same camera. The volume's
// grid goes in as an axis-aligned vtkImageData with the direction and origin in the prop's
// user matrix (every mapper honours that; not every mapper in VTK 9.1 honours an image's
// direction matrix).
class VtkView {
 public:
  VtkView(std::shared_ptr<const Volume> volume, std::vector<Substance> substances,
          VtkViewOptions options);
  ~VtkView();
  VtkView(const VtkView&) = delete;
  VtkView& operator=(const VtkView&) = delete;

  vtkRenderer* renderer() const;
  // The cut's cap, a renderer for layer 1 over renderer() that follows its camera: a window
  // showing the view adds both and has two layers.
  vtkRenderer* cap_layer() const;
  const VtkViewOptions& options() const;

  // The camera BSR's view describes: parallel projection, its rotation, pixel size and pan.
  void set_view(const View& view);
  // The clip polygon's plane clips the permeable substances on the viewer's side (surfaces
  // per substance; the ray cast clips the whole volume, having one mapper), as far as the
  // polygon's extent says: the whole plane, or inside the polygon's projection only.
  // with_cap false leaves the cut open (no intensity cap): rebuilding the cap costs a reslice
  // of the plane, too much on every step of a drag; call again with true on release.
  void set_clip(const std::optional<ClipPolygon>& clip, bool with_cap = true);
  void set_substance(std::size_t index, const Substance& substance);
  // Builds what edits left for the next frame (the cut's cap); render_offscreen calls it,
  // a window that renders the renderer itself calls it before each frame.
  void prepare_frame();
  // For a renderer whose camera is shared and moved by others (the viewer's one camera): takes
  // the view from the renderer's active camera without changing it, so the clip plane keeps
  // removing the viewer's side.
  void follow_camera();
  // The ray cast has one volume, so its clip plane cuts every substance, permeable or not;
  // true when that differs from what BSR shows (a clip is set and some substance is not
  // permeable), for the view to say so.
  bool clip_ignores_permeability() const;
  // What a caption adds where the view shows otherwise than BSR, each note as "  (...)":
  // where it cuts otherwise (the above), and where a ray cast has no depth to sample (a
  // volume one voxel thick along an axis: VTK's volume spans the voxel centres, BSR draws the
  // voxels' boxes). Empty where it shows as BSR does. The window's captions and compare's.
  std::string notes() const;

  // Time spent building the VTK pipeline's data (surface extraction, ms).
  double preparation_ms() const;

  // Renders into an offscreen window of the view's size (needs an X display, e.g. xvfb-run)
  // and reads the pixels back: rgba always; substance (frontmost index or kNoSubstance) when
  // identity_colours is on. Throws bsr::Error when VTK reports an error.
  Frame render_offscreen(double* frame_ms = nullptr);

  // The geometry of what the view shows, as BSR's frames carry it, for the bench to measure
  // every method alike (needs an X display, as render_offscreen). depth_mm (BSR's view-space
  // depth, +inf where none) from the z-buffer for the surfaces and the cut's cap, and from the
  // GPU ray cast's depth image (its first non-transparent sample); none from the CPU ray cast,
  // whose image VTK lays over the scene with no depth (has_geometry_depth). normal (world,
  // facing the viewer, zero where none) from the surfaces' normal pass: the normal their
  // shader lights with, within 0.3 degrees (internal/normal_pass.hpp); the cap's is the
  // plane's. rgba is the pass's own and shows nothing.
  Frame render_geometry();
  bool has_geometry_depth() const;
  bool has_geometry_normals() const;

  // The substance whose identity colour is nearest (r, g, b), or Frame::kNoSubstance.
  static std::int32_t decode_identity(std::uint8_t r, std::uint8_t g, std::uint8_t b);
  static void identity_colour(std::size_t index, double rgb[3]);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace bsr::vtk
