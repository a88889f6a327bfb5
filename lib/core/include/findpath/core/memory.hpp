// What a run would hold in memory, estimated before anything is allocated, and what the machine
// has to give: so that a scene too large is refused up front, with the estimate, instead of
// being killed half-way.
#pragma once

#include <cstdint>
#include <string>

#include "findpath/core/mesh.hpp"

namespace findpath {

class Model;

// Bytes this process can still allocate: /proc/meminfo's MemAvailable, lowered to what the
// cgroup's memory.max leaves, or the value of FINDPATH_MEMORY_LIMIT (bytes, or with a suffix
// K, M, G) if that is smaller. 0 if nothing is known (then nothing is refused).
double availableMemory();

// The share of availableMemory() a run may plan to use; the rest is left to everything else
// (the messages say "at most 80%").
constexpr double kMemoryShare = 0.8;

// "1.5 GiB", "730 MiB", "4 KiB", "12 bytes".
std::string formatBytes(double bytes);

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

// What a command can change to need less memory, besides the duration and the step.
enum class MemoryRemedy {
  None,
  SampleEvery,  // simulate: keep every K-th step (--sample-every)
  Jobs,         // sweep: fewer runs at once (--jobs)
};

// Throws ScenarioError (field "duration") if `copies` trajectories of the model at this sampling
// need more than 80% of `available` bytes (0: no limit); the message gives the estimate and, for
// `remedy`, the option value that would fit. `copies`: 1 for an RK4 run, 2 for a Bullet run
// beside its RK4 reference, twice the jobs of a sweep.
void requireTrajectoryMemory(const Model& model, int sampleEvery, int copies, double available,
                             MemoryRemedy remedy = MemoryRemedy::SampleEvery);

}  // namespace findpath
