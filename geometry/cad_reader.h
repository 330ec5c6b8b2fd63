#pragma once
// The OpenCASCADE half of the CAD reader (geometry/load_cad.h): read a STEP or IGES file and
// tessellate its solids. Built as its own library, libcondor_cad_reader.so, which load_cad opens
// the first time a CAD file is read (in a shared build): OpenCASCADE's twenty libraries and their
// ~100,000 symbol relocations, which every condor command resolved at start-up before, are then
// loaded by the runs that read STEP or IGES only (docs/performance.md, "Start-up").

#include <cstddef>
#include <vector>

#include "geometry/load_cad.h"
#include "geometry/triangle_mesh.h"

namespace condor {

/// What to read: a file by name, or STEP text in memory.
struct CadReadRequest {
  const char* label = "";       ///< names the source in messages
  const char* file = nullptr;   ///< the file to read; nullptr: read `bytes`
  const char* bytes = nullptr;  ///< STEP text, when file is nullptr
  std::size_t size = 0;         ///< bytes' length
  bool step = true;             ///< STEP (true) or IGES (false)
  CadTessellation tess;
};

/// The reader's entry point, looked up by this name in the library.
inline constexpr const char* kCadReaderSymbol = "condor_read_cad";

/// Reads and tessellates `request`; `parts` gets one mesh per solid (per shell, or all faces as one
/// part, when the file has no solids), vertices in µm from the file's unit, one vertex per
/// triangle corner of each face (not yet welded). Throws InvalidInput naming the label as
/// load_cad_bodies documents. Call it in the reader's child process (it changes OpenCASCADE's
/// session settings).
using CadReadFunction = void (*)(const CadReadRequest* request, std::vector<TriangleMesh>* parts);

}  // namespace condor

extern "C" void condor_read_cad(const condor::CadReadRequest* request,
                                std::vector<condor::TriangleMesh>* parts);
