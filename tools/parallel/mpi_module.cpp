// libbrvean_mpi.so: brvean's MPI calls (mpi_module.h), the only translation
// unit that includes mpi.h.
#include <mpi.h>

#include "parallel/mpi_module.h"

namespace {

int Init(int* argc, char*** argv, int* local_size) {
  int provided = 0;
  if (MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS) return 1;  // threads within a rank never call MPI
  MPI_Comm local;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &local);
  MPI_Comm_size(local, local_size);
  MPI_Comm_free(&local);
  return 0;
}
void Finalize() { MPI_Finalize(); }
void RankSize(int* rank, int* size) {
  MPI_Comm_rank(MPI_COMM_WORLD, rank);
  MPI_Comm_size(MPI_COMM_WORLD, size);
}
void Barrier() { MPI_Barrier(MPI_COMM_WORLD); }
void AllreduceMinloc(const int* in, int* out) {
  MPI_Allreduce(in, out, 1, MPI_2INT, MPI_MINLOC, MPI_COMM_WORLD);
}
void GatherInt(int value, int* all) { MPI_Gather(&value, 1, MPI_INT, all, 1, MPI_INT, 0, MPI_COMM_WORLD); }
void GathervChars(const char* data, int length, char* all, const int* lengths, const int* offsets) {
  MPI_Gatherv(data, length, MPI_CHAR, all, lengths, offsets, MPI_CHAR, 0, MPI_COMM_WORLD);
}
void BcastInt(int* value) { MPI_Bcast(value, 1, MPI_INT, 0, MPI_COMM_WORLD); }
void BcastChars(char* data, int length) { MPI_Bcast(data, length, MPI_CHAR, 0, MPI_COMM_WORLD); }

const BrveanMpiApi kApi = {kBrveanMpiApiVersion, Init,      Finalize,     RankSize,  Barrier,
                           AllreduceMinloc,      GatherInt, GathervChars, BcastInt,  BcastChars};

}  // namespace

extern "C" __attribute__((visibility("default"))) const BrveanMpiApi* brvean_mpi_api() { return &kApi; }
