/* The particle mapper's frames over several ranks (MPI through VTK's
 * multiprocess controller): which rank shows each pixel, and the passes of
 * every rank's own particles composited by depth, pass by pass
 * (pbvr_composite.h), so that no rank needs another's particles.
 *
 * Every call is collective: every rank of the controller makes it, with
 * the same image size and passes. */
#ifndef vtkPBVRPassCompositor_h
#define vtkPBVRPassCompositor_h

#include "pbvr_composite.h"
#include "pbvr_splat.h"

#include <cstddef>
#include <cstdint>
#include <vector>

class vtkMultiProcessController;

class vtkPBVRPassCompositor
{
public:
  explicit vtkPBVRPassCompositor(vtkMultiProcessController* c);
  ~vtkPBVRPassCompositor();
  vtkPBVRPassCompositor(const vtkPBVRPassCompositor&) = delete;
  vtkPBVRPassCompositor& operator=(const vtkPBVRPassCompositor&) = delete;
  vtkMultiProcessController* GetController() const { return this->Controller; }

  /* From every rank's scene depth (its own opaque geometry's, w h window
   * depths): the nearest at each pixel, and whether this rank shows the
   * pixel: the rank with the nearest scene there (the lowest one on a
   * tie) draws the particles' mean over its own scene, the others draw
   * nothing of them there, and the depth compositing of the ranks' images
   * keeps it. One all-reduce of 8 bytes a pixel. */
  bool ShareScene(const float* depth, size_t pixels);
  const std::vector<float>& NearestScene() const { return this->Nearest; }
  bool Shows(size_t pixel) const { return this->Owner[pixel] == this->Rank; }
  /* Zeroes the sums (4 + 1 floats a pixel) where this rank does not show. */
  void KeepShown(float* sum, float* depth_sum) const;

  /* Draws passes 0 .. passes - 1 of this rank's blocks against the nearest
   * scene (view.scene_depth is set to it), composites them with every
   * other rank's by bands, and returns in sum and depth_sum (pbvr_splat's
   * form) the pixels this rank shows, zero elsewhere. ShareScene first.
   * Returns 0, or -1 when memory ran out on some rank (the sums are then
   * zero everywhere: every rank knows). */
  int Composite(pbvr_splat_workspace* ws, pbvr_splat_view view, const pbvr_splat_block* blocks,
    int nblocks, int passes, int threads, int64_t held, float* sum, float* depth_sum,
    int64_t* drawn);

  /* Progressive passes: passes 0 .. passes - 1 of this rank's blocks
   * composited as Composite does and added to the composited sums kept
   * since RestartSums (or since the image's size changed); the pixels this
   * rank shows receive the sums so far in exact (PBVR_SPLAT_EXACT
   * integers a pixel, pbvr_splat_accumulate's form, the 1-rank sums bit
   * for bit), the others are left as they are. Returns 0, or -1 when
   * memory ran out on some rank (every rank knows; the kept sums go). */
  int CompositeMore(pbvr_splat_workspace* ws, pbvr_splat_view view, const pbvr_splat_block* blocks,
    int nblocks, int passes, int threads, int64_t held, uint64_t* exact, int64_t* drawn);
  void RestartSums();

  /* The percentile (pbvr_splat_percentile) of every rank's values
   * together, the same on every rank; *n: how many values in all. */
  double SharedPercentile(const std::vector<double>& values, double percentile, size_t* n);

  /* The last Composite: the most bytes it held at once on this rank beside
   * the particles and the sums (hits drawn, sorted and received, the
   * band's state, the scene), the most on any rank, the most particles
   * any rank held (`held`) and all ranks together, the hits this rank sent
   * to others, and the passes a batch. */
  int64_t LastBytes = 0, MostBytes = 0, MostHeld = 0, TotalHeld = 0;
  int64_t LastHitsSent = 0;
  int LastBatch = 0;

private:
  int CompositeBand(pbvr_composite* band, pbvr_splat_workspace* ws, pbvr_splat_view view,
    const pbvr_splat_block* blocks, int nblocks, int passes, int threads, int64_t held,
    int64_t* drawn, float* sum, float* depth_sum, uint64_t* exact);

  vtkMultiProcessController* Controller;
  int Rank = 0, Ranks = 1;
  std::vector<float> Nearest;
  std::vector<int32_t> Owner;
  pbvr_composite* Kept = nullptr; /* CompositeMore's band */
  int64_t KeptPixels = 0;
};

#endif
