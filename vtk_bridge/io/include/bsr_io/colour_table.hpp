#pragma once
#include <string>
#include <vector>

#include "bsr_io/loaded_volume.hpp"

namespace bsr::io {

// Names and colours for label values from a file beside a label map: an ITK-SNAP label
// description file (IDX R G B A VIS MSH "NAME", colours 0..255) or a 3D Slicer colour table
// (IDX NAME R G B A, 0..255), told apart by the quoted name. Throws bsr::Error naming the
// file and line of anything malformed.
std::vector<Segment> read_colour_table(const std::string& path);

// Replaces the volume's segments by the table's entries for the labels present in its data
// (with their voxel counts); labels the table does not name get default entries.
void apply_colour_table(LoadedVolume& volume, const std::vector<Segment>& table);

// A segment for every label in the data that has none yet: "label N" with a colour that
// depends only on N (hues a golden angle apart), so the same file always looks the same.
void add_default_segments(LoadedVolume& volume);

}  // namespace bsr::io
