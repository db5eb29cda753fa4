// The SOM stage over MPI ranks (core/distributed/communicator.h). Every rank holds all the
// stratified, z-scored windows (PrepareSomInputsDistributed with kEveryRank: the windows are
// about 1/100 of the frames' bytes). What is split is the BMU search, the O(n K d) part of
// every epoch and of the evaluation: rank r searches its contiguous share of the
// kBmuBlockSamples-sample blocks, the same GEMM blocks one process computes, and the BMUs,
// second BMUs and distances (12 bytes a window) are gathered to every rank in rank order.
// Each rank then forms the per-neuron sums, smooths them over the grid and updates the
// codebook itself, exactly as one process does (sums in sample order), so the codebooks,
// histories and reports are the same bits as one process for any rank count.
//
// The online trainer (Eq. 1) is sequential: under mpirun every rank runs it on the same
// windows (the same map, no speed-up); its evaluation's BMU search is split as above.
#pragma once

#include "bench/pipeline/distributed_features.h"
#include "core/distributed/communicator.h"
#include "core/som/bmu_search.h"

namespace nicobench::pipeline {

// A BMU search over the ranks of `world` (every rank must call it with the same codebook
// and samples, as the trainers do). `volume` (may be null) counts the bytes and seconds of
// the gathers; it must outlive the search. A single rank runs FindBmusInto.
som::BmuSearch RankSplitBmuSearch(const Communicator& world, CommunicationVolume* volume);

}  // namespace nicobench::pipeline
