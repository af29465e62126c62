# vtk_bridge/io: the input side. Two libraries:
# - bsr_io_files: the file gate (open, fstat, bounded reads, paths kept beside their header,
#   JSON with a nesting limit) and chunked inflation. No VTK, so the tracking library and the
#   application's documents use it too.
# - bsr_io: the volume readers (NRRD through Teem, VTK legacy / XML / MetaImage / NIfTI
#   through VTK's readers, DICOM series through GDCM), colour tables, volume pairing, scene
#   loading and orientation. Teem, GDCM and VTK's readers, no rendering.
find_package(ZLIB REQUIRED)
find_package(BZip2 REQUIRED)
find_package(nlohmann_json REQUIRED)

add_library(bsr_io_files
  src/file_gate.cpp
  src/inflate.cpp
)
add_library(bsr::io_files ALIAS bsr_io_files)
target_include_directories(bsr_io_files PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(bsr_io_files PUBLIC bsr_core nlohmann_json::nlohmann_json
                                   PRIVATE ZLIB::ZLIB BZip2::BZip2 bsr_warnings)

if(BSR_WITH_VTK)
  # Teem, the NRRD format's reference library (Debian libteem-dev).
  find_path(TEEM_INCLUDE_DIR teem/nrrd.h REQUIRED)
  find_library(TEEM_LIBRARY teem REQUIRED)
  # GDCM, for DICOM series (Debian libgdcm-dev), through its own API.
  find_package(GDCM REQUIRED)
  add_library(bsr_io
    src/nrrd_reader.cpp
    src/nrrd_data.cpp
    src/vtk_image_reader.cpp
    src/format_text.cpp
    src/nifti_check.cpp
    src/metaimage_check.cpp
    src/vtk_legacy_check.cpp
    src/vti_check.cpp
    src/vtk_messages.cpp
    src/volume_loader.cpp
    src/colour_table.cpp
    src/orientation.cpp
    src/scene_loader.cpp
    src/dicom_reader.cpp
    src/dicom_structure.cpp
  )
  add_library(bsr::io ALIAS bsr_io)
  target_include_directories(bsr_io PRIVATE ${TEEM_INCLUDE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(bsr_io PUBLIC bsr_io_files bsr_core VTK::CommonCore VTK::CommonDataModel
                                      VTK::CommonExecutionModel VTK::IOImage VTK::IOLegacy VTK::IOXML
                        PRIVATE ${TEEM_LIBRARY} gdcmMSFF ZLIB::ZLIB bsr_warnings)
  target_include_directories(bsr_io SYSTEM PRIVATE ${GDCM_INCLUDE_DIRS})
  vtk_module_autoinit(TARGETS bsr_io MODULES VTK::CommonCore VTK::CommonDataModel
                      VTK::CommonExecutionModel VTK::IOImage VTK::IOLegacy VTK::IOXML)
endif()
