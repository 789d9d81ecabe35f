#pragma once
// io: command-line flags and exit codes, CSV time series, JSON summaries, VTK XML output
// (.vti / .vtp / .pvd, numbered series) with a reader for the files it writes, binary
// checkpoints and progress lines.
#include "lbdem/io/checkpoint.hpp"
#include "lbdem/io/cli.hpp"
#include "lbdem/io/csv.hpp"
#include "lbdem/io/csv_reader.hpp"
#include "lbdem/io/json.hpp"
#include "lbdem/io/progress.hpp"
#include "lbdem/io/reference_profile.hpp"
#include "lbdem/io/series.hpp"
#include "lbdem/io/state_io.hpp"
#include "lbdem/io/vtk.hpp"
#include "lbdem/io/vtk_reader.hpp"
