// A Self-Organising Map: a fixed grid of neurons and their codebook (paper Sec. 3).
//
// Neurons are numbered row-major over the grid: neuron k sits at row k / cols, column
// k % cols. The codebook holds one neuron per column ([d x rows*cols], the project's "one
// sample per column" convention), which is the row-major [rows*cols, d] array of som.h5.
//
// SomMap is immutable (pattern 1 of ARCHITECTURE.md): trainers build a new map, BMU
// search and metrics read it, and any number of threads may share it.
#pragma once

#include <string>

#include "core/common/eigen_types.h"

namespace nicobench::som {

enum class Topology {
  // Square cells; grid neighbours are the 8 surrounding cells.
  kRectangular,
  // Odd-r offset hexagons: odd rows shift right by half a cell and rows are sqrt(3)/2
  // apart, so all 6 neighbours sit at grid distance 1.
  kHexagonal,
};

// "rectangular" / "hexagonal".
std::string TopologyName(Topology topology);
// @throws InputError naming `field` for any other string.
Topology ParseTopology(const std::string& name, const std::string& field);

// The geometry of a map: positions of neurons on the plane and who neighbours whom.
class SomGrid {
 public:
  // @throws InputError when rows or cols is < 1.
  SomGrid(int rows, int cols, Topology topology = Topology::kRectangular);

  int rows() const { return rows_; }
  int cols() const { return cols_; }
  int size() const { return rows_ * cols_; }
  Topology topology() const { return topology_; }

  int Row(int neuron) const { return neuron / cols_; }
  int Col(int neuron) const { return neuron % cols_; }
  int Index(int row, int col) const { return row * cols_ + col; }

  // Position of a neuron on the plane, in cell units (x = column axis, y = row axis).
  double X(int neuron) const;
  double Y(int neuron) const;
  // Squared Euclidean distance between two neurons on the plane, in cell units squared.
  // This is the distance the Gaussian neighbourhood h(i*, i) uses.
  double SquaredDistance(int a, int b) const;
  // True when a != b and they are adjacent: 8-neighbourhood (rectangular) or
  // 6-neighbourhood (hexagonal). The topographic error uses this definition.
  bool AreNeighbours(int a, int b) const;

 private:
  int rows_;
  int cols_;
  Topology topology_;
};

class SomMap {
 public:
  // @param codebook [d x grid.size()], column k = weight vector of neuron k.
  // @throws InputError when codebook has not grid.size() columns, has 0 rows, or holds a
  //   non-finite value.
  SomMap(SomGrid grid, MatrixXf codebook);

  const SomGrid& grid() const { return grid_; }
  // [d x K]
  const MatrixXf& codebook() const { return codebook_; }
  int dimension() const { return static_cast<int>(codebook_.rows()); }
  int size() const { return grid_.size(); }
  // Squared norms of the codebook columns [K], cached for BMU search.
  const VectorXf& squared_norms() const { return squared_norms_; }

 private:
  SomGrid grid_;
  MatrixXf codebook_;
  VectorXf squared_norms_;
};

}  // namespace nicobench::som
