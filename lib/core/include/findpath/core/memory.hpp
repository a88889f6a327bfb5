// What a run would hold in memory, estimated before anything is allocated, so that a scene too
// large is refused up front, with the estimate, instead of being killed half-way. How much the
// machine has is the caller's to measure: the core only compares.
#pragma once

#include <stdexcept>
#include <string>

#include "findpath/core/mesh.hpp"

namespace findpath {

class Model;

// The share of the available memory a run may plan to use; the rest is left to everything else
// (the messages say "at most 80%").
constexpr double kMemoryShare = 0.8;

// A refusal for lack of memory: what needs `need` bytes where `available` are available, in the
// words of a scenario field (a JSON path), and what would need less. The message reads
// "FILE: FIELD: WHAT needs about NEED, and findpath uses at most 80% of the AVAILABLE this machine
// has available; expected EXPECTED".
class MemoryError : public std::runtime_error {
 public:
  MemoryError(std::string field, std::string what, double need, double available,
              std::string expected, std::string file = "");
  const std::string& file() const { return file_; }
  const std::string& field() const { return field_; }
  const std::string& subject() const { return what_; }
  double need() const { return need_; }
  double available() const { return available_; }
  const std::string& expected() const { return expected_; }
  // The same refusal with more that would help ("..., or keep every K-th step with ..."), or
  // attributed to the scenario file it concerns.
  MemoryError withExpected(const std::string& expected) const;
  MemoryError inFile(const std::string& file) const;
  // "WHAT needs about NEED, ...; expected EXPECTED" without the field.
  std::string message() const;

 private:
  std::string file_, field_, what_;
  double need_, available_;
  std::string expected_;
};

// The spheres sphereCover(mesh, maxRadius) makes before it drops the nested ones (an upper bound
// of what it returns), computed from the triangles alone.
double coverSphereBound(const MeshData& mesh, double maxRadius);

// Bytes per cover sphere while the cover is built and held by the Model (sorting, the grid, the
// fixed antitarget's centre, radius, weight, name and owner). Measured on the window wall: peak
// RSS of `simulate` grew by 113 to 124 bytes per sphere of coverSphereBound (cover_radius 1.5,
// 0.5 and 0.25: 24 600, 344 000 and 1.38 million spheres); 160 leaves a margin.
constexpr double kBytesPerCoverSphere = 160.0;

// Samples a run keeps: one every sampleEvery steps, plus the first and the last.
double trajectorySamples(const Model& model, int sampleEvery);

// Bytes of one trajectory of the model: time, position, velocity and control of every object at
// every kept sample.
double trajectoryBytes(const Model& model, int sampleEvery);

// Throws MemoryError (field "duration", expected "a shorter duration or a larger step") if
// `copies` trajectories at this sampling need more than 80% of `available` bytes (0: no limit).
void requireTrajectoryMemory(const Model& model, int sampleEvery, int copies, double available);

}  // namespace findpath
