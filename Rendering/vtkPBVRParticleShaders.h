// GLSL of vtkPBVRParticleMapper (GLSL 1.50 through VTK's shader cache, which
// replaces //VTK::System::Dec and //VTK::Output::Dec).
#ifndef vtkPBVRParticleShaders_h
#define vtkPBVRParticleShaders_h

// Particles as squares (GL points). Mode 0: shaded colour (ensemble pass);
// 1: the selector's colour; 2 and 3: the particle index, low and high 24 bits.
static const char* const vtkPBVRParticleVS = R"GLSL(//VTK::System::Dec
#extension GL_ARB_shader_bit_encoding : enable
in vec3 vertexMC;
in vec4 colorIn;
in float scalarIn;     // with useLut: the colour array's value
in vec3 normalMC;
uniform int useLut;    // 1: colour = lut at scalarIn (lutRange, log10 with lutLog)
uniform sampler2D lut;
uniform vec2 lutRange;
uniform int lutLog;
uniform mat4 MCDCMatrix;
uniform mat4 MCVCMatrix;
uniform mat3 normalMatrix;
uniform float sidePixelsAtUnitW; // l (world) * VCDC[1][1] * viewport height / 2
uniform int seed;
uniform int shading;   // 1: Lambert with normalMC
uniform int parallelProjection;
uniform float ambient;
uniform float diffuse;
uniform float maxPointSize;
uniform int mode;
uniform int roundUp;   // selection: every particle at least one pixel
flat out vec4 particleColor;
flat out int particleIndex;

uint mix32(uint h)
{
  // lowbias32
  h ^= h >> 16; h *= 0x7FEB352Du;
  h ^= h >> 15; h *= 0x846CA68Bu;
  h ^= h >> 16;
  return h;
}

// A uniform number in [0, 1) of the particle itself (its position's bits and
// the seed), so the image does not depend on the particles' order, which
// differs when ParaView gathers several ranks' particles.
float uniformHash()
{
#ifdef GL_ARB_shader_bit_encoding
  uvec3 b = floatBitsToUint(vertexMC);
  uint h = mix32(b.x ^ mix32(b.y ^ mix32(b.z ^ (uint(seed) * 0x9E3779B9u))));
#else
  uint h = mix32(uint(gl_VertexID) ^ (uint(seed) * 0x9E3779B9u));
#endif
  return float(h >> 8) * (1.0 / 16777216.0);
}

void main()
{
  vec4 pos = MCDCMatrix * vec4(vertexMC, 1.0);
  particleIndex = gl_VertexID;
  float s = sidePixelsAtUnitW / pos.w;  // projected side in pixels
  float f = floor(s);
  // Side f or f + 1 with E[side²] = s².
  float p = (s * s - f * f) / (2.0 * f + 1.0);
  float n = f + ((uniformHash() < p) ? 1.0 : 0.0);
  if (roundUp == 1) n = max(n, 1.0);
  if (n < 0.5 || pos.w <= 0.0)
  {
    gl_Position = vec4(2.0, 2.0, 2.0, 1.0); // outside the clip volume
    gl_PointSize = 1.0;
    particleColor = vec4(0.0);
    return;
  }
  gl_Position = pos;
  gl_PointSize = min(n, maxPointSize);
  vec3 c = colorIn.rgb;
  if (useLut == 1)
  {
    float v = lutLog == 1 ? log(max(scalarIn, 1e-38)) * 0.4342944819 : scalarIn;
    float t = lutRange.y > lutRange.x ? (v - lutRange.x) / (lutRange.y - lutRange.x) : 0.0;
    // The texels sit at the middles of equal steps: clamp to the end texels.
    float halfTexel = 0.5 / float(textureSize(lut, 0).x);
    c = textureLod(lut, vec2(clamp(t, halfTexel, 1.0 - halfTexel), 0.5), 0.0).rgb;
  }
  if (shading == 1 && mode == 0)
  {
    vec3 nVC = normalMatrix * normalMC;
    float len = length(nVC);
    float lambert = 1.0;
    if (len > 0.0)
    {
      vec3 toLight = vec3(0.0, 0.0, 1.0);
      if (parallelProjection == 0)
        toLight = -normalize((MCVCMatrix * vec4(vertexMC, 1.0)).xyz);
      lambert = abs(dot(nVC / len, toLight));
    }
    c *= clamp(ambient + diffuse * lambert, 0.0, 1.0);
  }
  particleColor = vec4(c, 1.0);
}
)GLSL";

static const char* const vtkPBVRParticleFS = R"GLSL(//VTK::System::Dec
flat in vec4 particleColor;
flat in int particleIndex;
uniform sampler2D sceneDepth;
uniform ivec2 sceneDepthOrigin;
uniform int useSceneDepth;
uniform int mode;
uniform vec3 selectionColor;
//VTK::Output::Dec
void main()
{
  if (useSceneDepth == 1 &&
    gl_FragCoord.z >= texelFetch(sceneDepth, ivec2(gl_FragCoord.xy) + sceneDepthOrigin, 0).r)
    discard;
  if (mode == 0)
    gl_FragData[0] = particleColor;
  else if (mode == 1)
    gl_FragData[0] = vec4(selectionColor, 1.0);
  else
  {
    int idx = (mode == 2) ? particleIndex : ((particleIndex >> 24) & 0xff);
    gl_FragData[0] = vec4(float(idx % 256) / 255.0, float((idx / 256) % 256) / 255.0,
      float((idx / 65536) % 256) / 255.0, 1.0);
  }
}
)GLSL";

// Adds one pass image (rgb · hit, hit) to the sum, and the pass's depth
// where it hit to the depth sum (blending ONE, ONE).
static const char* const vtkPBVRAccumulateFS = R"GLSL(//VTK::System::Dec
in vec2 texCoord;
uniform sampler2D passImage;
uniform sampler2D passDepth;
//VTK::Output::Dec
void main()
{
  vec4 c = texture(passImage, texCoord);
  gl_FragData[0] = c;
  float grey = c.r + c.g + c.b;
  gl_FragData[1] = vec4(c.a * texture(passDepth, texCoord).r, grey * grey, 0.0, 0.0);
}
)GLSL";

// Mean of the passes over the scene: (sum.rgb / R, hits / R) blended with
// ONE, ONE_MINUS_SRC_ALPHA gives (Σ colour + (R - hits) · scene) / R.
static const char* const vtkPBVRResolveFS = R"GLSL(//VTK::System::Dec
in vec2 texCoord;
uniform sampler2D sumImage;
uniform float invPasses;
//VTK::Output::Dec
void main()
{
  gl_FragData[0] = texture(sumImage, texCoord) * invPasses;
}
)GLSL";

// Where the passes hit: their mean depth (written with the depth test LESS,
// so a nearer scene depth stays) and alpha 1, so that the depth compositing
// of several ranks' images (IceT) keeps the particles as it keeps opaque
// geometry.
static const char* const vtkPBVRDepthFS = R"GLSL(//VTK::System::Dec
in vec2 texCoord;
uniform sampler2D sumImage;
uniform sampler2D depthSum;
//VTK::Output::Dec
void main()
{
  float hits = texture(sumImage, texCoord).a;
  if (hits < 0.5)
    discard;
  gl_FragDepth = texture(depthSum, texCoord).r / hits;
  gl_FragData[0] = vec4(0.0, 0.0, 0.0, 1.0); // only alpha is written
}
)GLSL";

#endif
