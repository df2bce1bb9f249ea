/* The particle mapper's input, block by block: each vtkPolyData of particles
 * as arrays in pass order on the host (the input's own float arrays where
 * they already are in pass order: no copy), which the CPU path reads, and
 * the same arrays in OpenGL buffers, uploaded only when the OpenGL path or
 * a selection draws them. Private to vtkPBVRParticleMapper.
 */
#ifndef vtkPBVRParticleBlocks_h
#define vtkPBVRParticleBlocks_h

#include "vtkNew.h"
#include "vtkOpenGLBufferObject.h"
#include "vtkOpenGLVertexArrayObject.h"
#include "vtkSmartPointer.h"
#include "vtkType.h"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

class vtkDataArray;
class vtkDataObject;
class vtkObject;
class vtkPolyData;
class vtkWindow;

/* n tuples of float components, pointing into an array of the input or at
 * a copy made in pass order. */
struct vtkPBVRFloats
{
  const float* Data = nullptr;
  std::vector<float> Copy;
  vtkSmartPointer<vtkDataArray> Source;
};

struct vtkPBVRParticleBlock
{
  vtkPolyData* Data = nullptr; // not owned; identifies the block
  vtkMTimeType GatherTime = 0;
  unsigned int FlatIndex = 0;
  /* The particles of one side (one level of particles sized for a camera,
   * else all of them): l in object space, and where each pass starts. */
  struct Level
  {
    double Side = 0.0;
    std::vector<int64_t> Offsets; // R + 1, into the block's arrays
  };
  std::vector<Level> Levels;
  vtkIdType Count = 0;
  vtkPBVRFloats Points, Scalars, Normals; // Scalars: the colour array's values
  bool HasScalars = false;     // coloured through the lookup table
  bool HasNormals = false;
  std::string ScalarsName;     // the colour array they came from
  std::vector<unsigned char> Rgb; // without scalars: 3 bytes a particle, empty: white

  /* The OpenGL buffers (made by UploadGL). */
  bool Uploaded = false;
  vtkNew<vtkOpenGLBufferObject> PointBuffer, ColorBuffer, NormalBuffer, ScalarBuffer;
  vtkNew<vtkOpenGLVertexArrayObject> VAO;

  /* Reads the particles of pd (pass order, colours, normals, l); false with
   * an error on self when pd has no PBVRParticleSide. warnedNoColors: the
   * warning for particles without colours was given. */
  bool Gather(vtkPolyData* pd, const std::string& scalarsName, bool mapScalars,
    bool& warnedNoColors, vtkObject* self);
  /* The buffers for OpenGL (once; false when an upload failed). */
  bool UploadGL();
  void ReleaseGL();
  int RepeatLevel() const
  {
    return this->Levels.empty() ? 0 : static_cast<int>(this->Levels[0].Offsets.size()) - 1;
  }
};

/* The mapper's input as blocks, read again only when it changed. */
struct vtkPBVRParticleInput
{
  std::vector<std::unique_ptr<vtkPBVRParticleBlock>> Blocks;
  vtkDataObject* Data = nullptr; // not owned: the input the blocks were read from
  vtkMTimeType Time = 0;         // its time then
  bool WarnedNoColors = false;

  /* Reads the blocks of input's vtkPolyData leaves (those with points)
   * when they are not those already read with the same colouring
   * (*changed); false, with no blocks and an error on self, when a leaf
   * has no particle side. */
  bool Update(vtkDataObject* input, const std::string& scalarsName, bool mapScalars,
    vtkObject* self, bool* changed);
  /* The fewest passes of the blocks (0 without blocks). */
  int RepeatLevel() const;
  /* The particles of all blocks. */
  vtkIdType Count() const;
  /* Whether every block's OpenGL buffers are uploaded. */
  bool Uploaded() const;
  /* Uploads the blocks' OpenGL buffers where they are not yet: false, with
   * *failed the particles of the block that failed, when one did. */
  bool UploadGL(vtkIdType* failed);
  void Release();
};

/* The array whose values the lookup table colours: the named point array,
 * or the active scalars when no name is given; single-component only. */
vtkDataArray* vtkPBVRColorScalars(vtkPolyData* pd, const std::string& name);

#endif
