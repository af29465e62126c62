#pragma once
#include <vtkCamera.h>
#include <vtkMatrix4x4.h>
#include <vtkSmartPointer.h>

#include <glm/glm.hpp>

#include "bsr/view.hpp"
#include "bsr/volume.hpp"

namespace bsr::vtk {

// Sets a vtkCamera to the orthographic view BSR renders: parallel projection, BSR's
// rotation (eq. 1's T_V), pixel size r_V over the view's height, and the pan that moves c_V
// off the screen centre (eq. 3). The camera sits 4 bounding radii from the volume's centre
// and its clipping range holds the whole volume, so depths are comparable across views.
void apply_view(vtkCamera* camera, const Volume& volume, const View& view);

// The reverse, for a camera the user moved with the mouse: the BSR view it shows, at the
// given viewport size. Throws bsr::Error if the camera is not a parallel projection.
View view_from_camera(vtkCamera* camera, const Volume& volume, int width, int height);

// The axis-aligned world box (xmin, xmax, ymin, ymax, zmin, zmax) around every voxel box.
void world_bounds(const Volume& volume, double bounds[6]);

// A 4x4 matrix between VTK (row-major elements) and GLM (columns).
glm::dmat4 to_glm(vtkMatrix4x4* matrix);
vtkSmartPointer<vtkMatrix4x4> to_vtk_matrix(const glm::dmat4& matrix);

}  // namespace bsr::vtk
