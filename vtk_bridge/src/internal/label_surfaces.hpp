#pragma once
// The VTK surface view's geometry: one surface per substance, extracted from the label map by
// discrete flying edges (or discrete marching cubes) on the substance's own bounding box,
// padded with background so it closes at the grid's faces, optionally smoothed by a windowed
// sinc filter, with point normals.
#include <vector>

#include <vtkActor.h>
#include <vtkImageData.h>
#include <vtkSmartPointer.h>

#include "bsr/substance.hpp"
#include "bsr/volume.hpp"
#include "bsr_io/vtk_messages.hpp"

namespace bsr::vtk::detail {

// labels: the grid as VTK sees it (spacing applied, origin zero). One actor per substance,
// null where it has no voxels; the caller places and styles them. Throws bsr::Error naming the
// first error the pipelines report to trap.
std::vector<vtkSmartPointer<vtkActor>> extract_label_surfaces(
    vtkImageData* labels, const Volume& v, const std::vector<Substance>& substances,
    bool marching_cubes, int smoothing_iterations, io::VtkErrorTrap& trap);

}  // namespace bsr::vtk::detail
