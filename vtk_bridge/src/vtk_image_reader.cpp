#include "bsr_vtk/vtk_image_reader.hpp"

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
#include <filesystem>
#include <fstream>
#include <limits>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "bsr/error.hpp"
#include "internal/reader_support.hpp"
#include "internal/vtk_error_trap.hpp"

namespace bsr::vtk {

namespace {

namespace fs = std::filesystem;
using detail::ends_with;
using detail::fail;

std::string head_of(const std::string& path, std::size_t bytes) {
  std::ifstream in(path, std::ios::binary);
  std::string s(bytes, '\0');
  in.read(s.data(), static_cast<std::streamsize>(bytes));
  s.resize(static_cast<std::size_t>(in.gcount()));
  return s;
}

std::uint64_t checked_count(const std::string& path, const long long d[3],
                            const ReadOptions& options) {
  std::uint64_t n = 1;
  for (int a = 0; a < 3; ++a) {
    if (d[a] <= 0) {
      fail(path,
           "dimension " + std::to_string(a) + " is " + std::to_string(d[a]) + ", must be positive");
    }
    if (__builtin_mul_overflow(n, static_cast<std::uint64_t>(d[a]), &n))
      fail(path, "sizes overflow");
  }
  if (n > options.max_voxels) {
    fail(path,
         std::to_string(n) + " voxels is over the limit of " + std::to_string(options.max_voxels));
  }
  return n;
}

std::size_t vtk_type_size(const std::string& t) {
  if (t == "bit") return 1;
  if (t == "unsigned_char" || t == "char" || t == "signed_char") return 1;
  if (t == "unsigned_short" || t == "short") return 2;
  if (t == "unsigned_int" || t == "int" || t == "float") return 4;
  if (t == "unsigned_long" || t == "long" || t == "double" || t == "vtktypeint64" ||
      t == "vtktypeuint64") {
    return 8;
  }
  return 0;
}

// Legacy header: sizes and the bytes the data must take.
void precheck_legacy(const std::string& path, const ReadOptions& options, std::uint64_t file_size) {
  std::istringstream in(head_of(path, 4096));
  std::string line;
  std::getline(in, line);
  if (line.rfind("# vtk DataFile Version", 0) != 0) fail(path, "not a VTK legacy file");
  bool binary = false, structured = false;
  long long d[3] = {0, 0, 0};
  bool have_dims = false;
  std::size_t value_bytes = 0, components = 1;
  while (std::getline(in, line)) {
    std::istringstream w(line);
    std::string key;
    w >> key;
    if (key == "BINARY") binary = true;
    if (key == "DATASET") {
      std::string kind;
      w >> kind;
      structured = kind == "STRUCTURED_POINTS";
      if (!structured)
        fail(path, "holds a " + kind + " data set, not STRUCTURED_POINTS (an image)");
    }
    if (key == "DIMENSIONS") {
      if (!(w >> d[0] >> d[1] >> d[2])) fail(path, "DIMENSIONS line is malformed");
      have_dims = true;
    }
    if (key == "SCALARS") {
      std::string name, type;
      w >> name >> type;
      value_bytes = vtk_type_size(type);
      if (!(w >> components)) components = 1;
      break;
    }
    if (key == "COLOR_SCALARS") {
      std::string name;
      w >> name >> components;
      value_bytes = 1;  // binary colour scalars are unsigned bytes
      break;
    }
  }
  if (!structured) fail(path, "no DATASET STRUCTURED_POINTS in the header");
  if (!have_dims) fail(path, "no DIMENSIONS in the header");
  const std::uint64_t n = checked_count(path, d, options);
  if (binary && value_bytes > 0) {
    const std::uint64_t needed = n * value_bytes * components;
    if (needed > file_size) {
      fail(path, "is " + std::to_string(file_size) + " bytes but its " + std::to_string(n) +
                     " voxels need " + std::to_string(needed) + " (truncated?)");
    }
  } else if (n > file_size) {  // ASCII: at least one character a value
    fail(path, "is " + std::to_string(file_size) + " bytes, too short for " + std::to_string(n) +
                   " ASCII values (truncated?)");
  }
}

void precheck_xml(const std::string& path, const ReadOptions& options) {
  const std::string head = head_of(path, 8192);
  std::smatch m;
  static const std::regex extent(
      "WholeExtent=\"\\s*(-?\\d+)\\s+(-?\\d+)\\s+(-?\\d+)\\s+(-?\\d+)\\s+(-?\\d+)\\s+(-?\\d+)\\s*"
      "\"");
  if (head.find("type=\"ImageData\"") == std::string::npos)
    fail(path, "not a VTK XML ImageData file");
  if (!std::regex_search(head, m, extent)) fail(path, "no WholeExtent in the ImageData header");
  long long d[3];
  for (int a = 0; a < 3; ++a) d[a] = std::stoll(m[2 * a + 2]) - std::stoll(m[2 * a + 1]) + 1;
  checked_count(path, d, options);
}

void precheck_meta(const std::string& path, const ReadOptions& options) {
  std::istringstream in(head_of(path, 8192));
  std::string line;
  bool have = false;
  long long d[3] = {0, 0, 0};
  while (std::getline(in, line)) {
    const auto eq = line.find('=');
    if (eq == std::string::npos) continue;
    std::string key = line.substr(0, eq);
    key.erase(key.find_last_not_of(" \t") + 1);
    std::istringstream v(line.substr(eq + 1));
    if (key == "NDims") {
      int nd = 0;
      v >> nd;
      if (nd != 3) fail(path, "has " + std::to_string(nd) + " dimensions; a volume has 3");
    } else if (key == "DimSize") {
      if (!(v >> d[0] >> d[1] >> d[2])) fail(path, "DimSize is malformed");
      have = true;
    } else if (key == "TransformMatrix" || key == "Orientation" || key == "Rotation") {
      double m[9];
      for (double& x : m) v >> x;
      const double id[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
      for (int i = 0; i < 9; ++i) {
        if (std::abs(m[i] - id[i]) > 1e-9) {
          // VTK 9.1's MetaImage reader drops the orientation: refuse rather than misplace.
          fail(path, "has an oblique " + key + ", which this build's MetaImage reader would drop");
        }
      }
    } else if (key == "ElementDataFile") {
      break;
    }
  }
  if (!have) fail(path, "no DimSize in the MetaImage header");
  checked_count(path, d, options);
}

// NIfTI: the header, read by VTK without the data, against the cap and the file's size.
// NIfTI-1 and -2 headers hold 64-bit sizes, so the product is checked for overflow here.
void precheck_nifti(const std::string& path, vtkNIFTIImageHeader* h, const ReadOptions& options,
                    std::uint64_t file_size) {
  const auto nd = h->GetDim(0);
  if (nd < 3 || nd > 7) fail(path, "has " + std::to_string(nd) + " dimensions; a volume has 3");
  for (int a = 4; a <= nd; ++a) {
    if (h->GetDim(a) != 1) {
      fail(path, "has " + std::to_string(h->GetDim(a)) + " samples along dimension " +
                     std::to_string(a) + "; only single 3D volumes are read");
    }
  }
  const long long d[3] = {h->GetDim(1), h->GetDim(2), h->GetDim(3)};
  const std::uint64_t n = checked_count(path, d, options);
  const int bits = h->GetBitPix();
  if (bits <= 0 || bits % 8 != 0)
    fail(path, "bitpix " + std::to_string(bits) + " is not supported");
  if (!ends_with(path, ".gz")) {
    const auto offset = static_cast<std::uint64_t>(std::max<vtkTypeInt64>(h->GetVoxOffset(), 0));
    const std::uint64_t needed = offset + n * static_cast<std::uint64_t>(bits / 8);
    if (needed > file_size) {
      fail(path, "is " + std::to_string(file_size) + " bytes but its " + std::to_string(n) +
                     " voxels need " + std::to_string(needed) + " (truncated?)");
    }
  }
  for (int a = 1; a <= 3; ++a) {
    const double s = h->GetPixDim(a);
    if (!(std::isfinite(s) && s != 0.0)) {
      fail(path, "pixdim[" + std::to_string(a) + "] is " + std::to_string(s) +
                     ", must be finite and non-zero");
    }
  }
}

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
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  if (ec) fail(path, "cannot read: " + ec.message());
  if (size == 0) fail(path, "empty file");

  LoadedVolume out;
  out.path = path;
  vtkSmartPointer<vtkAlgorithm> reader;
  vtkSmartPointer<vtkNIFTIImageReader> nifti;
  if (ends_with(path, ".vtk")) {
    precheck_legacy(path, options, size);
    auto r = vtkSmartPointer<vtkStructuredPointsReader>::New();
    r->SetFileName(path.c_str());
    reader = r;
    out.format = "vtk legacy";
  } else if (ends_with(path, ".vti")) {
    precheck_xml(path, options);
    auto r = vtkSmartPointer<vtkXMLImageDataReader>::New();
    r->SetFileName(path.c_str());
    reader = r;
    out.format = "vti";
  } else if (ends_with(path, ".mha") || ends_with(path, ".mhd")) {
    precheck_meta(path, options);
    auto r = vtkSmartPointer<vtkMetaImageReader>::New();
    r->SetFileName(path.c_str());
    reader = r;
    out.format = "metaimage";
  } else if (ends_with(path, ".nii") || ends_with(path, ".nii.gz")) {
    nifti = vtkSmartPointer<vtkNIFTIImageReader>::New();
    nifti->SetFileName(path.c_str());
    reader = nifti;
    out.format = "nifti";
    out.encoding = ends_with(path, ".gz") ? "gzip" : "raw";
  } else {
    fail(path, "not a format read by read_vtk_image (.vtk, .vti, .mha, .mhd, .nii, .nii.gz)");
  }

  // Warnings are failures here too: a truncated file comes back as a warning and half an
  // image of zeros.
  detail::VtkErrorTrap trap;
  trap.watch(reader, true);
  auto guarded = [&](auto&& step) {
    try {
      step();
    } catch (const std::exception& e) {
      fail(path, std::string("VTK could not read it: ") + e.what());
    }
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
  };
  if (nifti) {
    guarded([&] { nifti->UpdateInformation(); });
    precheck_nifti(path, nifti->GetNIFTIHeader(), options, size);
  }
  guarded([&] { reader->Update(); });
  vtkImageData* image = vtkImageData::SafeDownCast(reader->GetOutputDataObject(0));
  if (!image) fail(path, "VTK returned no image");
  int d[3];
  image->GetDimensions(d);
  const long long dims[3] = {d[0], d[1], d[2]};
  const std::uint64_t n = checked_count(path, dims, options);
  vtkDataArray* scalars = image->GetPointData()->GetScalars();
  if (!scalars) fail(path, "has no point scalars");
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
      fail(path,
           "spacing " + std::to_string(a) + " is " + std::to_string(sp[a]) + ", must be positive");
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
  if (!(std::abs(glm::determinant(v.direction)) > 1e-6)) fail(path, "direction matrix is singular");
  out.scalar_type = scalar_type_of(scalars->GetDataType());
  const bool integer = scalars->GetDataType() != VTK_FLOAT && scalars->GetDataType() != VTK_DOUBLE;
  out.is_label_map = options.role == Role::Labels;
  out.min_value = std::numeric_limits<double>::infinity();
  out.max_value = -std::numeric_limits<double>::infinity();
  if (out.is_label_map) {
    if (!integer) fail(path, "a label map must have integer data");
    v.labels.resize(n);
  } else {
    v.intensity.resize(n);
    v.intensity_type = out.scalar_type == ScalarType::None ? ScalarType::Float32 : out.scalar_type;
  }
  // NIfTI's scl_slope/scl_inter calibrate stored values (VTK's reader leaves them to the
  // caller); slope 0 means none. A label map must not be rescaled: its values are names.
  double slope = 1.0, inter = 0.0;
  if (nifti) {
    const double s = nifti->GetRescaleSlope(), i = nifti->GetRescaleIntercept();
    if (!std::isfinite(s) || !std::isfinite(i)) fail(path, "scl_slope or scl_inter is not finite");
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
}

}  // namespace bsr::vtk
