#pragma once
// Raw volumes described by a header: MetaImage (.mhd with a separate data file, .mha with the
// data after the header) and detached NRRD (.nhdr). Internal to geometry (CtImport.cc opens them
// through openVolume).
#include <memory>
#include <string>

#include "geometry/CtImport.h"

namespace hfdib {

/// MetaImage (https://itk.org/Wiki/ITK/MetaIO/Documentation): NDims 3, whole DimSize,
/// ElementType MET_UCHAR or MET_USHORT, either byte order, one channel, no rotation
/// (TransformMatrix the identity), ElementDataFile a file or LOCAL, HeaderSize (bytes skipped; -1:
/// the data are the file's last bytes), CompressedData (zlib). Throws InputError naming the key.
std::unique_ptr<SliceReader> openMetaImage(const std::string& header, double voxelSize_m,
                                           double spacingUnit_m);

/// NRRD with a detached header: type uchar/ushort, dimension 3, encoding raw or gzip, spacings or
/// space directions, byte skip. Throws InputError naming the field.
std::unique_ptr<SliceReader> openNrrd(const std::string& header, double voxelSize_m,
                                      double spacingUnit_m);

}  // namespace hfdib
