#pragma once
/// The MPI C API, and only it. Open MPI's <mpi.h> otherwise declares its deprecated C++
/// bindings, whose inline members need libmpi_cxx, which the build does not link (it links
/// MPI::MPI_C). Include this header, never <mpi.h> directly.
#ifndef OMPI_SKIP_MPICXX
#define OMPI_SKIP_MPICXX 1
#endif
#ifndef MPICH_SKIP_MPICXX
#define MPICH_SKIP_MPICXX 1
#endif
#include <mpi.h>
