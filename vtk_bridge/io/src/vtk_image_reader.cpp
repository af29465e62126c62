#include "bsr_io/vtk_image_reader.hpp"

#include <vtkAlgorithm.h>
#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkMatrix3x3.h>
#include <vtkMatrix4x4.h>
#include <vtkMetaImageReader.h>
#include <vtkNIFTIImageHeader.h>
#include <vtkNIFTIImageReader.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>
#include <vtkStructuredPointsReader.h>
#include <vtkXMLImageDataReader.h>

#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "bsr/error.hpp"
#include "bsr_io/file_gate.hpp"
#include "bsr_io/vtk_messages.hpp"
#include "internal/reader_support.hpp"
#include "internal/vtk_formats.hpp"

namespace bsr::io {

namespace {

using detail::ends_with;

bool is_finite_matrix(vtkMatrix4x4* m) {
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) {
      if (!std::isfinite(m->GetElement(r, c))) return false;
    }
  }
  return true;
}

// NIfTI's geometry into LPS. VTK's reader gives voxel (I, J, K) at spacing * (I, J, K) and a
// matrix M from there to NIfTI's RAS world (qfac already folded in: when qfac is -1 VTK
// reverses the slices so that M stays a rotation). The sform (method 3) is used when its code
// is set and it is a rotation times a scale, as nibabel and Slicer do; otherwise the qform
// (method 2, always rigid); otherwise the Analyze scaling alone (method 1). The sform's
// columns may carry a scale of their own, so spacing is taken from their lengths. RAS -> LPS
// negates the first two world axes.
void nifti_geometry(const std::string& path, vtkNIFTIImageReader* r, LoadedVolume& out) {
  vtkNIFTIImageHeader* h = r->GetNIFTIHeader();
  Volume& v = out.volume;
  vtkMatrix4x4* m = nullptr;
  if (h->GetSFormCode() > 0 && r->GetSFormMatrix()) {
    vtkMatrix4x4* s = r->GetSFormMatrix();
    if (!is_finite_matrix(s)) fail(path, "sform is not finite");
    glm::dmat3 a(1.0);
    for (int c = 0; c < 3; ++c) {
      for (int row = 0; row < 3; ++row) a[c][row] = s->GetElement(row, c);
    }
    const glm::dmat3 g = glm::transpose(a) * a;
    double shear = 0.0;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        if (i != j) shear = std::max(shear, std::abs(g[i][j]) / std::sqrt(g[i][i] * g[j][j]));
      }
    }
    if (shear <= 1e-4) {
      m = s;
      out.space = "RAS (sform)";
    } else {
      detail::warn(out, "sform is sheared (cosine " + std::to_string(shear) +
                            " between axes); using the qform instead");
    }
  }
  if (!m && h->GetQFormCode() > 0 && r->GetQFormMatrix()) {
    m = r->GetQFormMatrix();
    if (!is_finite_matrix(m)) fail(path, "qform is not finite");
    out.space = "RAS (qform)";
  }
  glm::dmat3 dir(1.0);
  glm::dvec3 origin(0.0);
  if (m) {
    for (int c = 0; c < 3; ++c) {
      glm::dvec3 col(m->GetElement(0, c), m->GetElement(1, c), m->GetElement(2, c));
      const double len = glm::length(col);
      if (!(len > 0.0)) fail(path, "orientation axis " + std::to_string(c) + " is zero");
      v.spacing[c] *= len;
      dir[c] = col / len;
    }
    origin = glm::dvec3(m->GetElement(0, 3), m->GetElement(1, 3), m->GetElement(2, 3));
  } else {
    out.space = "";  // Analyze-style: no orientation in the file
    detail::warn(out, "has neither qform nor sform; axes taken as LPS-aligned");
  }
  if (!(std::abs(glm::determinant(dir)) > 1e-6)) fail(path, "orientation matrix is singular");
  if (m) {
    const glm::dmat3 ras_to_lps(glm::dvec3(-1, 0, 0), glm::dvec3(0, -1, 0), glm::dvec3(0, 0, 1));
    dir = ras_to_lps * dir;
    origin = ras_to_lps * origin;
  }
  v.direction = dir;
  v.origin = origin;
}

// The first component of every tuple (colour scalars of label maps carry the label there).
template <typename F>
void each_value(vtkDataArray* a, std::size_t n, F&& f) {
  for (std::size_t i = 0; i < n; ++i) f(i, a->GetComponent(static_cast<vtkIdType>(i), 0));
}

ScalarType scalar_type_of(int t) {
  switch (t) {
    case VTK_UNSIGNED_CHAR:
      return ScalarType::UInt8;
    case VTK_SIGNED_CHAR:
    case VTK_CHAR:
      return ScalarType::Int8;
    case VTK_UNSIGNED_SHORT:
      return ScalarType::UInt16;
    case VTK_SHORT:
      return ScalarType::Int16;
    case VTK_FLOAT:
      return ScalarType::Float32;
    default:
      return ScalarType::None;
  }
}

}  // namespace

LoadedVolume read_vtk_image(const std::string& path, const ReadOptions& options) {
  return guard_file(path, [&] {
    File file = File::open(path, "volume");
    if (file.size() == 0) fail(path, "empty file");

    LoadedVolume out;
    out.path = path;
    vtkSmartPointer<vtkAlgorithm> reader;
    vtkSmartPointer<vtkNIFTIImageReader> nifti;
    // Every name VTK opens is the checked file itself: /proc/self/fd/N, or for the readers that
    // want an extension or data files beside their header, a private folder of links to them.
    std::optional<LinkFolder> alias;
    std::vector<std::pair<std::string, File>> data_files;  // open while VTK reads through alias
    if (ends_with(path, ".vtk")) {
      detail::check_vtk_legacy(file, options);
      auto r = vtkSmartPointer<vtkStructuredPointsReader>::New();
      r->SetFileName(file.proc_path().c_str());
      reader = r;
      out.format = "vtk legacy";
    } else if (ends_with(path, ".vti")) {
      detail::check_vti(file, options);
      auto r = vtkSmartPointer<vtkXMLImageDataReader>::New();
      r->SetFileName(file.proc_path().c_str());
      reader = r;
      out.format = "vti";
    } else if (ends_with(path, ".mha") || ends_with(path, ".mhd")) {
      detail::MetaInfo meta = detail::check_metaimage(file, options);
      alias.emplace();
      const std::string header =
          alias->add(ends_with(path, ".mha") ? "volume.mha" : "volume.mhd", file);
      for (const auto& [name, f] : meta.data_files) alias->add(name, f);
      auto r = vtkSmartPointer<vtkMetaImageReader>::New();
      r->SetFileName(header.c_str());
      reader = r;
      data_files = std::move(meta.data_files);
      out.format = "metaimage";
    } else if (ends_with(path, ".nii") || ends_with(path, ".nii.gz")) {
      const bool gz = ends_with(path, ".gz");
      detail::check_nifti(file, gz, options);
      alias.emplace();
      const std::string name = alias->add(gz ? "volume.nii.gz" : "volume.nii", file);
      nifti = vtkSmartPointer<vtkNIFTIImageReader>::New();
      nifti->SetFileName(name.c_str());
      reader = nifti;
      out.format = "nifti";
      out.encoding = gz ? "gzip" : "raw";
    } else {
      fail(path, "not a format read by read_vtk_image (.vtk, .vti, .mha, .mhd, .nii, .nii.gz)");
    }

    // Warnings are failures here too: a truncated file comes back as a warning and half an
    // image of zeros. Whatever VTK would print (the executive's blocks, generic warnings) is
    // captured and becomes the one line.
    VtkOutputCapture capture;
    VtkErrorTrap trap;
    trap.watch(reader, true);
    const bool metaio = out.format == "metaimage";
    auto guarded = [&](auto&& step) {
      std::string printed;  // MetaIO's own std::cerr, its first line
      try {
        // Held only around MetaIO, whose failures go straight to std::cerr: the capture is
        // process-wide, and nothing else should wait on it.
        std::optional<StderrCapture> cerr_capture;
        if (metaio) cerr_capture.emplace();
        step();
        if (cerr_capture) printed = cerr_capture->first_line();
      } catch (const std::exception& e) {
        fail(path, std::string("VTK could not read it: ") + e.what());
      }
      // MetaIO says what was wrong ("ElementType required and not defined."); VTK's reader
      // then only that it could not parse the file.
      if (!printed.empty()) fail(path, "MetaIO: " + quote(printed));
      if (trap.caught()) {
        const std::string line = trap.line();
        // The one warning that leaves a whole, correctly placed volume: an sform whose
        // handedness differs from the qform's qfac. The sform is then used as it is (its
        // reflection kept in the direction matrix), and the user is told.
        if (nifti && line.find("is flipped compared to QFormMatrix") != std::string::npos) {
          detail::warn(out, "VTK: " + line);
          trap.clear();
          return;
        }
        fail(path, "VTK: " + line);
      }
      for (const auto& m : capture.messages()) {
        if (nifti && m.find("is flipped compared to QFormMatrix") != std::string::npos) continue;
        fail(path, "VTK: " + VtkErrorTrap::last_line(m));
      }
    };
    if (nifti) guarded([&] { nifti->UpdateInformation(); });
    guarded([&] { reader->Update(); });
    vtkImageData* image = vtkImageData::SafeDownCast(reader->GetOutputDataObject(0));
    if (!image) fail(path, "VTK returned no image");
    int d[3];
    image->GetDimensions(d);
    const long long dims[3] = {d[0], d[1], d[2]};
    const std::uint64_t n = detail::checked_count(path, dims, options);
    vtkDataArray* scalars = image->GetPointData()->GetScalars();
    if (!scalars) fail(path, "has no point scalars");
    if (scalars->GetNumberOfComponents() != 1) {
      fail(path, "has " + std::to_string(scalars->GetNumberOfComponents()) +
                     " components a voxel; a label map or intensity image has one");
    }
    if (static_cast<std::uint64_t>(scalars->GetNumberOfTuples()) != n) {
      fail(path, std::to_string(scalars->GetNumberOfTuples()) + " values for " + std::to_string(n) +
                     " voxels (truncated?)");
    }
    double sp[3], org[3];
    image->GetSpacing(sp);
    image->GetOrigin(org);
    Volume& v = out.volume;
    for (int a = 0; a < 3; ++a) {
      v.dims[a] = d[a];
      if (!(std::isfinite(sp[a]) && sp[a] > 0.0)) {
        fail(path, "spacing " + std::to_string(a) + " is " + std::to_string(sp[a]) +
                       ", must be positive");
      }
      if (!std::isfinite(org[a])) fail(path, "origin is not finite");
      v.spacing[a] = sp[a];
      v.origin[a] = org[a];
    }
    if (nifti) {
      nifti_geometry(path, nifti, out);
    } else {
      const vtkMatrix3x3* dir = image->GetDirectionMatrix();
      for (int c = 0; c < 3; ++c) {
        for (int r = 0; r < 3; ++r) v.direction[c][r] = dir->GetElement(r, c);
      }
    }
    if (!(std::abs(glm::determinant(v.direction)) > 1e-6))
      fail(path, "direction matrix is singular");
    out.scalar_type = scalar_type_of(scalars->GetDataType());
    out.disk_type = scalars->GetDataTypeAsString();
    const bool integer =
        scalars->GetDataType() != VTK_FLOAT && scalars->GetDataType() != VTK_DOUBLE;
    out.is_label_map = options.role == Role::Labels;
    out.min_value = std::numeric_limits<double>::infinity();
    out.max_value = -std::numeric_limits<double>::infinity();
    if (out.is_label_map) {
      if (!integer) fail(path, "a label map must have integer data");
      v.labels.resize(n);
    } else {
      v.intensity.resize(n);
      v.intensity_type =
          out.scalar_type == ScalarType::None ? ScalarType::Float32 : out.scalar_type;
    }
    // NIfTI's scl_slope/scl_inter calibrate stored values (VTK's reader leaves them to the
    // caller); slope 0 means none. A label map must not be rescaled: its values are names.
    double slope = 1.0, inter = 0.0;
    if (nifti) {
      const double s = nifti->GetRescaleSlope(), i = nifti->GetRescaleIntercept();
      if (!std::isfinite(s) || !std::isfinite(i))
        fail(path, "scl_slope or scl_inter is not finite");
      if (s != 0.0 && (s != 1.0 || i != 0.0)) {
        if (out.is_label_map) {
          fail(path, "a label map must not be rescaled (scl_slope " + std::to_string(s) +
                         ", scl_inter " + std::to_string(i) + ")");
        }
        slope = s;
        inter = i;
        v.intensity_type = ScalarType::Float32;
      }
    }
    bool bad = false;
    each_value(scalars, n, [&](std::size_t i, double x) {
      x = x * slope + inter;
      if (!std::isfinite(x)) bad = true;
      out.min_value = std::min(out.min_value, x);
      out.max_value = std::max(out.max_value, x);
      if (out.is_label_map) {
        v.labels[i] = static_cast<std::uint16_t>(std::clamp(x, 0.0, 65535.0));
      } else {
        v.intensity[i] = static_cast<float>(x);
      }
    });
    if (bad) fail(path, "data contain NaN or infinity");
    if (out.is_label_map && (out.min_value < 0.0 || out.max_value > 65535.0)) {
      fail(path, "label values must be 0..65535");
    }
    return out;
  });
}

}  // namespace bsr::io
