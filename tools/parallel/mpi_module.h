// The MPI calls brvean makes, as a table of plain C functions that the module
// libbrvean_mpi.so (mpi_module.cpp, linked with MPI) fills in. The brvean
// executable does not link MPI: it loads the module only when an MPI launcher
// started it (distributed.cpp), so that every other run does not pay for
// loading OpenMPI and its libraries (2.2 ms of a 6.5 ms start-up).
#pragma once

extern "C" {

struct BrveanMpiApi {
  int version;  // kBrveanMpiApiVersion
  // MPI_Init_thread (funneled); the ranks on this machine. 0 on success.
  int (*init)(int* argc, char*** argv, int* local_size);
  void (*finalize)();
  void (*rank_size)(int* rank, int* size);
  void (*barrier)();
  // MPI_Allreduce of one MPI_2INT with MPI_MINLOC.
  void (*allreduce_minloc)(const int* in, int* out);
  // MPI_Gather of one int to rank 0 (all: size ints there, else unused).
  void (*gather_int)(int value, int* all);
  // MPI_Gatherv of chars to rank 0.
  void (*gatherv_chars)(const char* data, int length, char* all, const int* lengths, const int* offsets);
  void (*bcast_int)(int* value);
  void (*bcast_chars)(char* data, int length);
};

// The module's one exported symbol.
const BrveanMpiApi* brvean_mpi_api();
}

constexpr int kBrveanMpiApiVersion = 1;
