// The cut's cap for the VTK views (internal/clip_cap.hpp).
#include "internal/clip_cap.hpp"

#include <vtkCellArray.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkShaderProperty.h>
#include <vtkTexture.h>
#include <vtkUniforms.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

#include "bsr/shading.hpp"
#include "bsr_vtk/vtk_view.hpp"

namespace bsr::vtk::detail {

namespace {

// Nearest-voxel sampling of the grid at a world point; -1 outside.
std::int64_t voxel_at(const Volume& volume, const glm::dvec3& world) {
  const glm::dvec3 ijk = volume.world_to_index(world);
  std::int64_t idx[3];
  for (int a = 0; a < 3; ++a) {
    const double r = std::floor(ijk[a] + 0.5);
    if (!(r >= 0.0 && r < static_cast<double>(volume.dims[a]))) return -1;
    idx[a] = static_cast<std::int64_t>(r);
  }
  return idx[0] + volume.dims[0] * (idx[1] + volume.dims[1] * idx[2]);
}

// After VTK's texture lookup: a texel with no cap is discarded (no colour, no depth); in the
// geometry pass (set_cap_flat) the cap is one opaque colour.
constexpr const char* kCapTexelImpl = R"(//VTK::TCoord::Impl
  if (gl_FragData[0].a <= 0.0) {
    discard;
  }
  if (bsrCapFlat == 1) {
    gl_FragData[0] = vec4(bsrCapFlatColour, 1.0);
  }
)";

}  // namespace

std::vector<glm::dvec3> cap_outline(const Volume& volume, const ClipPolygon& clip,
                                    const glm::dvec3& n) {
  if (clip.extent == ClipExtent::Polygon) return clip.vertices;
  // The box's corners and their signed distances d = n . (c - p0) to the plane; each of the
  // 12 edges whose ends lie on opposite sides (or on it) crosses it at c0 + d0/(d0-d1) (c1-c0).
  const glm::dvec3 p0 = clip.vertices[0];
  const std::array<glm::dvec3, 8> corner = volume.box_corners();
  double d[8];
  for (std::size_t c = 0; c < corner.size(); ++c) d[c] = glm::dot(n, corner[c] - p0);
  std::vector<glm::dvec3> points;
  for (int a = 0; a < 8; ++a) {
    for (const int bit : {1, 2, 4}) {
      if (a & bit) continue;
      const int b = a | bit;
      if ((d[a] > 0.0 && d[b] > 0.0) || (d[a] < 0.0 && d[b] < 0.0)) continue;
      if (d[a] == d[b]) continue;  // an edge lying in the plane: its ends come from other edges
      points.push_back(corner[a] + (d[a] / (d[a] - d[b])) * (corner[b] - corner[a]));
    }
  }
  if (points.size() < 3) return {};
  // In order around their centroid, in a basis of the plane; points closer than a micrometre
  // (the plane through a corner meets three edges there) are one.
  glm::dvec3 centre(0.0);
  for (const auto& p : points) centre += p;
  centre /= static_cast<double>(points.size());
  const glm::dvec3 e1 = glm::normalize(glm::abs(n.x) < 0.9 ? glm::cross(n, glm::dvec3(1, 0, 0))
                                                           : glm::cross(n, glm::dvec3(0, 1, 0)));
  const glm::dvec3 e2 = glm::cross(n, e1);
  std::sort(points.begin(), points.end(), [&](const glm::dvec3& p, const glm::dvec3& q) {
    return std::atan2(glm::dot(p - centre, e2), glm::dot(p - centre, e1)) <
           std::atan2(glm::dot(q - centre, e2), glm::dot(q - centre, e1));
  });
  std::vector<glm::dvec3> outline;
  for (const auto& p : points) {
    if (outline.empty() || glm::length(p - outline.back()) > 1e-3) outline.push_back(p);
  }
  while (outline.size() > 1 && glm::length(outline.front() - outline.back()) <= 1e-3) {
    outline.pop_back();
  }
  if (outline.size() < 3) return {};
  return outline;
}

vtkSmartPointer<vtkActor> make_clip_cap(const Volume& volume,
                                        const std::vector<Substance>& substances,
                                        const std::vector<glm::dvec3>& polygon, const glm::dvec3& n,
                                        const IntensityNormalisation& intensity,
                                        bool identity_colours) {
  const auto& poly = polygon;
  const glm::dvec3 e1 = glm::normalize(poly[1] - poly[0]);
  const glm::dvec3 e2 = glm::normalize(glm::cross(n, e1));
  double s0 = 0.0, s1 = 0.0, t0 = 0.0, t1 = 0.0;
  std::vector<glm::dvec2> st;
  for (const auto& p : poly) {
    const glm::dvec2 q(glm::dot(p - poly[0], e1), glm::dot(p - poly[0], e2));
    st.push_back(q);
    s0 = std::min(s0, q.x);
    s1 = std::max(s1, q.x);
    t0 = std::min(t0, q.y);
    t1 = std::max(t1, q.y);
  }
  // A quarter voxel per texel: where the nearest voxel changes along the plane the cap is
  // off by at most an eighth of a voxel (BSR samples at each pixel's own ray). At most
  // 2048 a side.
  const double texel = 0.25 * std::min({volume.spacing.x, volume.spacing.y, volume.spacing.z});
  const int ns = std::clamp(static_cast<int>(std::ceil((s1 - s0) / texel)), 1, 2048);
  const int nt = std::clamp(static_cast<int>(std::ceil((t1 - t0) / texel)), 1, 2048);
  const double ds = (s1 - s0) / ns, dt = (t1 - t0) / nt;
  // Inside the convex polygon: on the same side of every edge.
  auto inside = [&](const glm::dvec2& q) {
    double sign = 0.0;
    for (std::size_t i = 0; i < st.size(); ++i) {
      const glm::dvec2 a = st[i], b = st[(i + 1) % st.size()];
      const double c = (b.x - a.x) * (q.y - a.y) - (b.y - a.y) * (q.x - a.x);
      if (c == 0.0) continue;
      if (sign == 0.0) sign = c;
      if (c * sign < 0.0) return false;
    }
    return true;
  };
  std::vector<std::int32_t> index_of(65536, -1);
  for (std::size_t i = 0; i < substances.size(); ++i) {
    const Substance& sub = substances[i];
    if (sub.visible && sub.permeable) index_of[sub.label] = static_cast<std::int32_t>(i);
  }
  // The texels, row b = t, column a = s; alpha 0 where the cap has none (the shader discards
  // them, so they leave no depth either).
  auto texels = vtkSmartPointer<vtkImageData>::New();
  texels->SetDimensions(ns, nt, 1);
  texels->AllocateScalars(VTK_UNSIGNED_CHAR, 4);
  auto* px = static_cast<unsigned char*>(texels->GetScalarPointer());
  std::fill(px, px + 4 * static_cast<std::size_t>(ns) * static_cast<std::size_t>(nt), 0);
  std::size_t covered = 0;
  for (int b = 0; b < nt; ++b) {
    for (int a = 0; a < ns; ++a) {
      const glm::dvec2 q(s0 + (a + 0.5) * ds, t0 + (b + 0.5) * dt);
      if (!inside(q)) continue;
      const std::int64_t v = voxel_at(volume, poly[0] + q.x * e1 + q.y * e2);
      if (v < 0) continue;
      const std::int32_t s = index_of[volume.labels[static_cast<std::size_t>(v)]];
      if (s < 0) continue;
      double c[3];
      const Substance& sub = substances[static_cast<std::size_t>(s)];
      if (identity_colours) {
        VtkView::identity_colour(static_cast<std::size_t>(s), c);
      } else if (volume.has_intensity()) {
        // As BSR paints the cut: the intensity through the substance's center/window.
        const float g = apply_window(intensity(volume.intensity[static_cast<std::size_t>(v)]),
                                     sub.center, sub.window);
        c[0] = c[1] = c[2] = g;
      } else {
        c[0] = sub.colour.r;
        c[1] = sub.colour.g;
        c[2] = sub.colour.b;
      }
      // As transparent as its substance, as BSR composites the cut (compositing_stage.cpp,
      // paint_cut); identity colours are opaque. At least one level, so that a cap at an
      // opacity that rounds to 0 is still a cap (it leaves depth, as before).
      const double alpha = identity_colours ? 1.0 : static_cast<double>(sub.opacity);
      unsigned char* t = px + 4 * (static_cast<std::size_t>(b) * ns + static_cast<std::size_t>(a));
      for (int k = 0; k < 3; ++k) t[k] = static_cast<unsigned char>(std::lround(255.0 * c[k]));
      t[3] = static_cast<unsigned char>(std::max(1L, std::lround(255.0 * alpha)));
      ++covered;
    }
  }
  if (covered == 0) return nullptr;
  // One quad over the texels' rectangle, texture coordinates 0..1 across it.
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  auto tcoords = vtkSmartPointer<vtkFloatArray>::New();
  tcoords->SetNumberOfComponents(2);
  for (const auto& [u, w] : {std::pair{0, 0}, {1, 0}, {1, 1}, {0, 1}}) {
    const glm::dvec3 p = poly[0] + (u ? s1 : s0) * e1 + (w ? t1 : t0) * e2;
    points->InsertNextPoint(p.x, p.y, p.z);
    const float uv[2] = {static_cast<float>(u), static_cast<float>(w)};
    tcoords->InsertNextTypedTuple(uv);
  }
  auto cells = vtkSmartPointer<vtkCellArray>::New();
  const vtkIdType quad[4] = {0, 1, 2, 3};
  cells->InsertNextCell(4, quad);
  auto data = vtkSmartPointer<vtkPolyData>::New();
  data->SetPoints(points);
  data->SetPolys(cells);
  data->GetPointData()->SetTCoords(tcoords);
  auto texture = vtkSmartPointer<vtkTexture>::New();
  texture->SetInputData(texels);
  texture->SetColorModeToDirectScalars();
  texture->InterpolateOff();  // a texel is a voxel's value: nearest, as the quads were
  texture->RepeatOff();
  texture->EdgeClampOn();
  auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  mapper->SetInputData(data);
  mapper->ScalarVisibilityOff();
  auto cap = vtkSmartPointer<vtkActor>::New();
  cap->SetMapper(mapper);
  cap->SetTexture(texture);
  cap->GetProperty()->LightingOff();
  cap->GetShaderProperty()->AddFragmentShaderReplacement("//VTK::TCoord::Impl", true, kCapTexelImpl,
                                                         false);
  set_cap_flat(cap, false, glm::dvec3(0.0));
  return cap;
}

void set_cap_flat(vtkActor* cap, bool flat, const glm::dvec3& rgb) {
  vtkUniforms* f = cap->GetShaderProperty()->GetFragmentCustomUniforms();
  f->SetUniformi("bsrCapFlat", flat ? 1 : 0);
  const float c[3] = {static_cast<float>(rgb.x), static_cast<float>(rgb.y),
                      static_cast<float>(rgb.z)};
  f->SetUniform3f("bsrCapFlatColour", c);
}

}  // namespace bsr::vtk::detail
