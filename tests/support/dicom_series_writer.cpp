#include "support/dicom_series_writer.hpp"

#include <gdcmAttribute.h>
#include <gdcmDataElement.h>
#include <gdcmImage.h>
#include <gdcmImageWriter.h>
#include <gdcmMediaStorage.h>
#include <gdcmTrace.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace bsr::test {

void write_dicom_series(const Volume& v, const std::string& folder, const DicomSeriesSpec& spec) {
  gdcm::Trace::WarningOff();  // GDCM's writer warns on stderr of what it fills in itself
  const auto cols = static_cast<unsigned>(v.dims[0]);
  const auto rows = static_cast<unsigned>(v.dims[1]);
  for (std::int64_t k = 0; k < v.dims[2]; ++k) {
    gdcm::ImageWriter w;
    gdcm::Image& image = w.GetImage();
    image.SetNumberOfDimensions(2);
    image.SetDimension(0, cols);
    image.SetDimension(1, rows);
    image.SetPixelFormat(gdcm::PixelFormat::INT16);
    image.SetPhotometricInterpretation(gdcm::PhotometricInterpretation::MONOCHROME2);
    image.SetTransferSyntax(spec.implicit_vr ? gdcm::TransferSyntax::ImplicitVRLittleEndian
                                             : gdcm::TransferSyntax::ExplicitVRLittleEndian);
    const glm::dvec3 p = v.index_to_world(glm::dvec3(0.0, 0.0, static_cast<double>(k)));
    const double origin[3] = {p.x, p.y, p.z};
    image.SetOrigin(origin);
    image.SetOrigin(2, p.z);  // a two-dimensional image's SetOrigin takes x and y alone
    const double cosines[6] = {v.direction[0].x, v.direction[0].y, v.direction[0].z,
                               v.direction[1].x, v.direction[1].y, v.direction[1].z};
    image.SetDirectionCosines(cosines);
    image.SetSpacing(0, v.spacing.x);  // along a row: between columns
    image.SetSpacing(1, v.spacing.y);
    image.SetSlope(spec.slope);
    image.SetIntercept(spec.intercept);
    std::vector<std::int16_t> stored(static_cast<std::size_t>(cols) * rows);
    for (std::size_t i = 0; i < stored.size(); ++i) {
      const double value = v.intensity[static_cast<std::size_t>(k) * stored.size() + i];
      stored[i] = static_cast<std::int16_t>(std::lround((value - spec.intercept) / spec.slope));
    }
    gdcm::DataElement pixels(gdcm::Tag(0x7fe0, 0x0010));
    pixels.SetByteValue(reinterpret_cast<const char*>(stored.data()),
                        static_cast<std::uint32_t>(stored.size() * sizeof(std::int16_t)));
    image.SetDataElement(pixels);

    gdcm::DataSet& ds = w.GetFile().GetDataSet();
    const char* ct = gdcm::MediaStorage::GetMSString(gdcm::MediaStorage::CTImageStorage);
    gdcm::DataElement sop(gdcm::Tag(0x0008, 0x0016));
    sop.SetByteValue(ct, static_cast<std::uint32_t>(std::strlen(ct)));
    sop.SetVR(gdcm::VR::UI);
    ds.Replace(sop);
    gdcm::Attribute<0x0020, 0x000e> series;
    series.SetValue(spec.series_uid);
    ds.Replace(series.GetAsDataElement());
    gdcm::Attribute<0x0008, 0x0060> modality;
    modality.SetValue("CT");
    ds.Replace(modality.GetAsDataElement());
    gdcm::Attribute<0x0008, 0x103e> description;
    description.SetValue(spec.description);
    ds.Replace(description.GetAsDataElement());
    gdcm::Attribute<0x0020, 0x0013> instance;
    instance.SetValue(static_cast<int>(k + 1));
    ds.Replace(instance.GetAsDataElement());

    const std::string name = spec.names.empty() ? "slice_" + std::to_string(k) + ".dcm"
                                                : spec.names[static_cast<std::size_t>(k)];
    const std::string path = (std::filesystem::path(folder) / name).string();
    w.SetFileName(path.c_str());
    if (!w.Write()) throw std::runtime_error("GDCM could not write " + path);
  }
}

}  // namespace bsr::test
