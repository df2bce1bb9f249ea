/* What one execution of the PBVR filter decides for the whole scene, before
 * any block is sampled, and the steps that decide it:
 *  1. the scene over every block and process: its bounds (D, the diagonal),
 *     its cells, the sampled array's range and name (MPI all-reduces that
 *     every process makes, whatever it holds);
 *  2. the particle side: l = D / P, or the ladder D 2^(-j/2) of particles
 *     sized for a camera (pbvr_sizing, fitted to the scene's box), and the
 *     unit distance u;
 *  3. the density table ρ(s) from the opacity function (the paper's eq. 1),
 *     or ParaView's default ramp over the array's range;
 *  4. LAYERED's pre-generated particles (§3.1);
 *  5. the colour table, sampled from the lookup table;
 *  6. the repeat level R that keeps the expected count within the particle
 *     budget, coarsening camera-sized particles when R = 1 is still over it.
 * The filter keeps the last plan: the view sampling reads the sizing it
 * chose from there. */
#ifndef vtkPBVRScenePlan_h
#define vtkPBVRScenePlan_h

#include "vtkType.h"

extern "C"
{
#include "pbvr_density.h"
#include "pbvr_layered.h"
#include "pbvr_sizing.h"
}

#include <functional>
#include <string>
#include <vector>

class vtkDataArray;
class vtkPBVRSamplingFilter;
class vtkPolyData;
class vtkScalarsToColors;
class vtkDataSet;

/* One block of the input as the filter samples it. */
struct vtkPBVRBlock
{
  vtkDataSet* Grid = nullptr; /* vtkPBVRSampledGrid's */
  vtkPolyData* Output = nullptr;
  std::string Label;           /* how messages name it: "Block 3 'wall': ", "Input: " */
  vtkDataArray* Array = nullptr; /* the array to sample; nullptr: it has none */
  bool CellScalars = false;
  vtkDataArray* Carried = nullptr; /* the colour array, when it is not the sampled one */
  bool CarriedCells = false;
  bool NoColorArray = false; /* a colour array is named and this block has none */
  int MeshUse = -1;      /* -1: not asked for yet this execution; else its vtkPBVRMeshUse */
  double MeshSeconds = 0.0; /* this execution's time getting its kept mesh (conversion, or the checks) */
  vtkIdType Skipped = 0; /* its cells that are not 3D */
};

struct vtkPBVRScenePlan
{
  /* 1. The scene. */
  double Bounds[6] = { 0, -1, 0, -1, 0, -1 }; /* x min, x max, y min, ... */
  vtkIdType Cells = 0;
  double ArrayRange[2] = { 0.0, 0.0 };
  std::string ArrayName; /* the particles' scalar is named after it (or the colour array) */
  double D = 0.0;
  bool Distributed = false; /* several processes share the scene */
  /* 2. The particle side (the ladder's D when Sized) and u. */
  double ParticleSide = 0.0, UnitDistance = 0.0;
  bool Sized = false;
  pbvr_sizing Sizing{};
  /* 3, 4, 5. */
  pbvr_density_table Table{};
  pbvr_pregen Pregen{};
  std::vector<unsigned char> Colors; /* vtkPBVRColorTable::Size RGB entries */
  double ColorRange[2] = { 0.0, 1.0 };
  /* 6. */
  int RepeatLevel = 0; /* R used: the filter's, or lower to fit its ParticleBudget */
  int Coarsening = 0;  /* levels the budget coarsened camera-sized particles by */
  int BudgetCount = -1; /* how the budget counted this process's blocks: 1 all from the cell
                           hierarchy, 0 one or more by Exact's counting pass, -1 no count */
  /* 7. Each block's n (and N_in, layered) per cell, written by the first
   * run of further passes (SamplePasses) and read by the next ones
   * (pbvr_params.cell_n); empty until written. */
  struct CellCounts
  {
    std::vector<float> N;
    std::vector<uint32_t> NIn;
  };
  std::vector<CellCounts> PassCounts;

  /* Levels of particle sides (1 unless Sized), and the side of level k (0: coarsest). */
  int Levels() const { return this->Sized ? this->Sizing.level_max - this->Sizing.level_min + 1 : 1; }
  double LevelSide(int k) const;

  /* The steps, in order; each reports its errors on the filter and returns
   * false after one. */
  void Reduce(vtkPBVRSamplingFilter* f, const std::vector<vtkPBVRBlock>& blocks);
  bool SizeParticles(vtkPBVRSamplingFilter* f);
  bool BuildDensity(vtkPBVRSamplingFilter* f, const std::vector<vtkPBVRBlock>& blocks);
  bool Pregenerate(vtkPBVRSamplingFilter* f);
  void SampleColors(vtkScalarsToColors* lut);
  /* R within the budget, from the expected count per pass over the scene
   * (countPerPass, which every process calls); warns once per change of
   * (R, coarsening), remembered in `warned`. */
  void FitBudget(vtkPBVRSamplingFilter* f, const std::function<double()>& countPerPass,
    int warned[2]);

  vtkPBVRScenePlan() = default;
  vtkPBVRScenePlan(const vtkPBVRScenePlan&) = delete;
  vtkPBVRScenePlan& operator=(const vtkPBVRScenePlan&) = delete;
  ~vtkPBVRScenePlan();
};

#endif
