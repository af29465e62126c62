// The polygon cut in the surfaces' and the GPU ray cast's fragment shaders
// (internal/prism_cut.hpp).
#include "internal/prism_cut.hpp"

#include <vtkShaderProperty.h>
#include <vtkUniforms.h>

#include <array>
#include <cassert>
#include <cmath>

namespace bsr::vtk::detail {

namespace {

// After VTK's own clipping (//VTK::Clip::Impl), before any colour is computed. The loop runs
// to the constant bound: GLSL ES-style drivers want constant loop bounds.
constexpr const char* kPrismImpl = R"(//VTK::Clip::Impl
  if (bsrPrismOn == 1) {
    bool bsrInside = true;
    for (int k = 0; k < 8; ++k) {
      if (k < bsrPrismEdges &&
          bsrPrismEdge[k].x * gl_FragCoord.x + bsrPrismEdge[k].y * gl_FragCoord.y +
          bsrPrismEdge[k].z < 0.0) {
        bsrInside = false;
      }
    }
    if (bsrInside && gl_FragCoord.z < bsrPrismPlane.x + bsrPrismPlane.y * gl_FragCoord.x +
                                      bsrPrismPlane.z * gl_FragCoord.y) {
      discard;
    }
  }
)";

// At the start of the ray cast, around VTK's own clipping of the ray's range. The fragment's
// display position comes from gl_FragCoord as the ray cast derives its ray from it (through
// in_windowLowerLeftCorner and in_inverseWindowSize, which also hold when the mapper renders
// at a reduced image size), scaled to the renderer's viewport, bsrViewport = (x, y, w, h).
constexpr const char* kVolumePrismInit = R"(
  bool bsrCutsRay = true;
  if (bsrPrismOn == 1) {
    vec2 bsrPixel = bsrViewport.xy + (gl_FragCoord.xy - in_windowLowerLeftCorner) *
                                     in_inverseWindowSize * bsrViewport.zw;
    bsrCutsRay = bsrPrismEdges > 0;
    for (int k = 0; k < 8; ++k) {
      if (k < bsrPrismEdges &&
          bsrPrismEdge[k].x * bsrPixel.x + bsrPrismEdge[k].y * bsrPixel.y +
          bsrPrismEdge[k].z < 0.0) {
        bsrCutsRay = false;
      }
    }
  }
  if (bsrCutsRay) {
  //VTK::Clipping::Init
  }
)";

void set_edge_uniforms(vtkUniforms* f, int on, const PrismUniforms& u) {
  f->SetUniformi("bsrPrismOn", on);
  f->SetUniformi("bsrPrismEdges", u.on ? u.edges : 0);
  f->SetUniform3fv("bsrPrismEdge", static_cast<int>(ClipPolygon::kMaxVertices), u.edge);
}

}  // namespace

PrismUniforms prism_uniforms(vtkRenderer* renderer, const std::vector<glm::dvec3>& polygon) {
  assert(renderer && polygon.size() <= ClipPolygon::kMaxVertices);
  PrismUniforms u;
  const std::size_t n = polygon.size();
  if (n < ClipPolygon::kMinVertices) return u;
  // Window x, y (pixels, bottom-left origin) and depth [0, 1]; on the stack, once a frame.
  std::array<glm::dvec3, ClipPolygon::kMaxVertices> q;
  for (std::size_t i = 0; i < n; ++i) {
    renderer->SetWorldPoint(polygon[i].x, polygon[i].y, polygon[i].z, 1.0);
    renderer->WorldToDisplay();
    const double* d = renderer->GetDisplayPoint();
    q[i] = glm::dvec3(d[0], d[1], d[2]);
  }
  // Twice the signed area, for the edges' orientation; a projection with less than a
  // hundredth of a pixel has no interior.
  double area2 = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    area2 += q[i].x * q[(i + 1) % n].y - q[(i + 1) % n].x * q[i].y;
  }
  if (!(std::abs(area2) > 0.02) || !std::isfinite(area2)) return u;
  const double orient = area2 > 0.0 ? 1.0 : -1.0;
  for (std::size_t i = 0; i < n; ++i) {
    const glm::dvec3& a = q[i];
    const glm::dvec3& b = q[(i + 1) % n];
    // Inside: (b - a) x (p - a) has the polygon's orientation.
    const double ex = -(b.y - a.y) * orient, ey = (b.x - a.x) * orient;
    u.edge[i][0] = static_cast<float>(ex);
    u.edge[i][1] = static_cast<float>(ey);
    u.edge[i][2] = static_cast<float>(-(ex * a.x + ey * a.y));
  }
  // The plane's window depth is affine in (x, y) under a parallel projection (and planes stay
  // planes under a perspective one): z = a + b x + c y through the widest triangle of vertices.
  std::size_t bi = 0, bj = 1, bk = 2;
  double best = 0.0;
  for (std::size_t j = 1; j + 1 < n; ++j) {
    for (std::size_t k = j + 1; k < n; ++k) {
      const double t =
          std::abs((q[j].x - q[0].x) * (q[k].y - q[0].y) - (q[k].x - q[0].x) * (q[j].y - q[0].y));
      if (t > best) {
        best = t;
        bj = j;
        bk = k;
      }
    }
  }
  const glm::dvec3 p = q[bi], r = q[bj] - p, s = q[bk] - p;
  const double det = r.x * s.y - s.x * r.y;
  if (!(std::abs(det) > 0.0)) return u;
  const double b = (r.z * s.y - s.z * r.y) / det, c = (r.x * s.z - s.x * r.z) / det;
  u.plane[0] = static_cast<float>(p.z - b * p.x - c * p.y);
  u.plane[1] = static_cast<float>(b);
  u.plane[2] = static_cast<float>(c);
  u.edges = static_cast<int>(n);
  u.on = 1;
  return u;
}

void add_prism_cut(vtkActor* actor) {
  vtkShaderProperty* sp = actor->GetShaderProperty();
  sp->AddFragmentShaderReplacement("//VTK::Clip::Impl", true, kPrismImpl, false);
  set_prism_uniforms(actor, PrismUniforms{});
}

void set_prism_uniforms(vtkActor* actor, const PrismUniforms& u) {
  vtkUniforms* f = actor->GetShaderProperty()->GetFragmentCustomUniforms();
  set_edge_uniforms(f, u.on, u);
  f->SetUniform3f("bsrPrismPlane", u.plane);
}

void add_prism_cut(vtkVolume* volume) {
  // First: before VTK replaces //VTK::Clipping::Init with its code, inside the block above.
  volume->GetShaderProperty()->AddFragmentShaderReplacement("//VTK::Clipping::Init", true,
                                                            kVolumePrismInit, false);
  set_prism_uniforms(volume, nullptr, false, PrismUniforms{});
}

void set_prism_uniforms(vtkVolume* volume, vtkRenderer* renderer, bool polygon,
                        const PrismUniforms& u) {
  vtkUniforms* f = volume->GetShaderProperty()->GetFragmentCustomUniforms();
  set_edge_uniforms(f, polygon ? 1 : 0, u);
  float viewport[4] = {0.0f, 0.0f, 1.0f, 1.0f};
  if (renderer) {
    const int* corner = renderer->GetOrigin();
    const int* size = renderer->GetSize();
    viewport[0] = static_cast<float>(corner[0]);
    viewport[1] = static_cast<float>(corner[1]);
    viewport[2] = static_cast<float>(size[0]);
    viewport[3] = static_cast<float>(size[1]);
  }
  f->SetUniform4f("bsrViewport", viewport);
}

}  // namespace bsr::vtk::detail
