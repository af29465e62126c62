#include "vtkBSRPrismRayCastMapper.h"

#include <vtkFixedPointRayCastImage.h>
#include <vtkObjectFactory.h>
#include <vtkPlaneCollection.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkTimerLog.h>
#include <vtkVolume.h>

#include <algorithm>
#include <cassert>
#include <cmath>

vtkStandardNewMacro(vtkBSRPrismRayCastMapper);

void vtkBSRPrismRayCastMapper::SetPrism(int numberOfEdges, const float (*edges)[3]) {
  assert(numberOfEdges >= 0 && numberOfEdges <= MaximumEdges);
  assert(numberOfEdges == 0 || edges);
  this->PrismOn = true;
  this->PrismEdges = std::clamp(numberOfEdges, 0, MaximumEdges);
  for (int k = 0; k < this->PrismEdges; ++k) {
    for (int c = 0; c < 3; ++c) this->PrismEdge[k][c] = edges[k][c];
  }
}

void vtkBSRPrismRayCastMapper::RemovePrism() {
  this->PrismOn = false;
  this->PrismEdges = 0;
}

bool vtkBSRPrismRayCastMapper::InsidePrism(double x, double y) const {
  if (this->PrismEdges == 0) return false;
  for (int k = 0; k < this->PrismEdges; ++k) {
    const double* e = this->PrismEdge[k];
    if (e[0] * x + e[1] * y + e[2] < 0.0) return false;
  }
  return true;
}

bool vtkBSRPrismRayCastMapper::ComputePrismSpans(vtkRenderer* ren) {
  int inUse[2], origin[2], imageViewport[2];
  this->RayCastImage->GetImageInUseSize(inUse);
  this->RayCastImage->GetImageOrigin(origin);
  this->RayCastImage->GetImageViewportSize(imageViewport);
  const int* size = ren->GetSize();      // the viewport, pixels
  const int* corner = ren->GetOrigin();  // its lower left corner in the window
  // Image pixel i's ray passes through NDC 2 (i + origin + 1/2) / imageViewport - 1
  // (vtkFixedPointVolumeRayCastMapper::ComputeRayInfo), the display pixel centre
  // corner + (i + origin + 1/2) s, s = viewport size / image viewport size.
  const double sx = static_cast<double>(size[0]) / std::max(1, imageViewport[0]);
  const double sy = static_cast<double>(size[1]) / std::max(1, imageViewport[1]);
  const auto px = [&](int i) { return corner[0] + (i + origin[0] + 0.5) * sx; };
  const double big = 1e9;  // beyond any image: spans are clamped before conversion to int

  const int* rows = this->RowBounds;
  this->SavedRowBounds.assign(rows, rows + 2 * inUse[1]);
  this->PrismSpans.assign(2 * static_cast<std::size_t>(inUse[1]), 0);
  this->LastPrismRays = 0;
  for (int j = 0; j < inUse[1]; ++j) {
    const int lo = rows[2 * j], hi = rows[2 * j + 1];
    int* span = &this->PrismSpans[2 * static_cast<std::size_t>(j)];
    span[0] = 0;
    span[1] = -1;  // none, unless the row meets the prism
    if (lo > hi || this->PrismEdges == 0) continue;
    const double y = corner[1] + (j + origin[1] + 0.5) * sy;
    // The row's span: every edge a x + b y + c >= 0, i.e. x >= -(b y + c) / a for a > 0 and
    // x <= for a < 0; an edge parallel to the row keeps all of it or none.
    double xlo = -big, xhi = big;
    bool empty = false;
    for (int k = 0; k < this->PrismEdges && !empty; ++k) {
      const double* e = this->PrismEdge[k];
      const double r = -(e[1] * y + e[2]);
      if (e[0] > 0.0) {
        xlo = std::max(xlo, r / e[0]);
      } else if (e[0] < 0.0) {
        xhi = std::min(xhi, r / e[0]);
      } else if (r > 0.0) {
        empty = true;
      }
    }
    if (empty || !(xlo <= xhi)) continue;
    // Pixel indices of the span, then its ends settled by the test itself (the division
    // rounds; the test is what the GPU's shader and the surfaces' shader apply).
    const double ilo_f = std::clamp((xlo - corner[0]) / sx - origin[0] - 0.5, -big, big);
    const double ihi_f = std::clamp((xhi - corner[0]) / sx - origin[0] - 0.5, -big, big);
    int a = static_cast<int>(std::max<double>(lo, std::ceil(ilo_f)));
    int b = static_cast<int>(std::min<double>(hi, std::floor(ihi_f)));
    while (a <= b && !this->InsidePrism(px(a), y)) ++a;
    while (b >= a && !this->InsidePrism(px(b), y)) --b;
    if (a > b) continue;
    while (a - 1 >= lo && this->InsidePrism(px(a - 1), y)) --a;
    while (b + 1 <= hi && this->InsidePrism(px(b + 1), y)) ++b;
    span[0] = a;
    span[1] = b;
    this->LastPrismRays += b - a + 1;
  }
  return this->LastPrismRays > 0;
}

void vtkBSRPrismRayCastMapper::SetRowsTo(Part part) {
  const std::size_t n = this->SavedRowBounds.size() / 2;
  for (std::size_t j = 0; j < n; ++j) {
    const int lo = this->SavedRowBounds[2 * j], hi = this->SavedRowBounds[2 * j + 1];
    const int a = this->PrismSpans[2 * j], b = this->PrismSpans[2 * j + 1];
    int* row = this->RowBounds + 2 * j;
    const bool none = a > b;  // the row misses the prism: all of it lies left
    switch (part) {
      case Part::Left:
        row[0] = lo;
        row[1] = none ? hi : a - 1;
        break;
      case Part::Right:
        row[0] = none ? 0 : b + 1;
        row[1] = none ? -1 : hi;
        break;
      case Part::Inside:
        row[0] = a;
        row[1] = b;
        break;
    }
  }
}

void vtkBSRPrismRayCastMapper::Render(vtkRenderer* ren, vtkVolume* vol) {
  const bool planes = this->ClippingPlanes && this->ClippingPlanes->GetNumberOfItems() > 0;
  const int blend = this->GetBlendMode();
  const bool supported = blend == COMPOSITE_BLEND || blend == MAXIMUM_INTENSITY_BLEND ||
                         blend == MINIMUM_INTENSITY_BLEND || blend == ADDITIVE_BLEND;
  this->LastPrismRays = 0;
  if (!this->PrismOn || !planes || !supported) {
    // The superclass's one pass (and its message for an unsupported blend).
    this->Superclass::Render(ren, vol);
    return;
  }
  vtkNew<vtkTimerLog> timer;
  timer->StartTimer();
  // vtkFixedPointVolumeRayCastMapper::Render's sequence, with the rays cast in three parts.
  // Written out here because VTK 9.1 gives no narrower hook: RenderSubVolume, the one step
  // that differs, is not virtual, and Render runs it once (vtkFixedPointVolumeRayCastMapper.h).
  // A VTK upgrade must be checked against that sequence (abort checks, timing, the stored
  // render time); tests/render/polygon_cut_test.cpp compares this sequence's frame outside the
  // prism with the superclass's own uncut frame, pixel for pixel.
  double origin[3] = {0.0, 0.0, 0.0}, spacing[3] = {0.0, 0.0, 0.0};
  int extent[6] = {0, 0, 0, 0, 0, 0};
  this->PerImageInitialization(ren, vol, 0, origin, spacing, extent);
  this->PerVolumeInitialization(ren, vol);
  vtkRenderWindow* window = ren->GetRenderWindow();
  const auto aborted = [&] {
    if (!window || !window->CheckAbortStatus()) return false;
    this->AbortRender();
    return true;
  };
  if (aborted()) return;
  this->PerSubVolumeInitialization(ren, vol, 0);  // row bounds, z-buffer, the planes in voxels
  if (aborted()) return;

  const bool inside = this->ComputePrismSpans(ren);
  // Left and right of the prism: uncut.
  const int transformedPlanes = this->NumTransformedClippingPlanes;
  this->NumTransformedClippingPlanes = 0;
  this->SetRowsTo(Part::Left);
  this->RenderSubVolume();
  if (inside) {
    this->SetRowsTo(Part::Right);
    this->RenderSubVolume();
  }
  this->NumTransformedClippingPlanes = transformedPlanes;
  // Inside: cut by the planes.
  if (inside) {
    this->SetRowsTo(Part::Inside);
    this->RenderSubVolume();
  }
  // The frame's own bounds, which the next frame's ComputeRowBounds clears by.
  std::copy(this->SavedRowBounds.begin(), this->SavedRowBounds.end(), this->RowBounds);
  if (aborted()) return;

  this->DisplayRenderedImage(ren, vol);
  timer->StopTimer();
  this->TimeToDraw = timer->GetElapsedTime();
  // As the superclass stores it, for its sample distance adjustment.
  this->StoreRenderTime(
      ren, vol,
      static_cast<float>(this->TimeToDraw * this->ImageSampleDistance * this->ImageSampleDistance *
                         (1.0 + 0.66 * (this->SampleDistance - this->OldSampleDistance) /
                                    this->OldSampleDistance)));
  this->SampleDistance = this->OldSampleDistance;
}
