#pragma once
/// GLSL 4.50 sources of the renderer's passes. Conventions shared by all of them: view space is
/// right-handed with the camera looking down -z; the G-buffer holds sRGB albedo (RGBA8), the
/// view-space normal encoded as n/2 + 1/2 (RGB10_A2) and window depth (32-bit float); lighting
/// is computed in linear light and written back as sRGB.

namespace superdem::render::shaders {

/// Sphere impostors: one instanced 4-vertex strip per sphere, a screen rectangle that bounds
/// the sphere's projection; the fragment shader intersects the pixel's ray with the sphere (and
/// the clip planes) and writes the exact depth of the hit.
inline constexpr const char* sphere_vertex = R"(#version 450 core
layout(location = 0) in vec4 centre_radius;
layout(location = 1) in vec4 colour;
uniform mat4 view;
uniform mat4 projection;
uniform mat4 inverse_projection;
uniform bool perspective;
flat out vec3 centre;
flat out float radius;
flat out vec3 albedo;
out vec3 ray_origin;
out vec3 ray_direction;
void main() {
  vec2 corner = vec2(gl_VertexID & 1, gl_VertexID >> 1);
  centre = (view * vec4(centre_radius.xyz, 1.0)).xyz;
  radius = centre_radius.w;
  albedo = colour.rgb;
  vec2 lo = vec2(1e30), hi = vec2(-1e30);
  if (!perspective) {
    lo = (projection * vec4(centre - vec3(radius), 1.0)).xy;
    hi = (projection * vec4(centre + vec3(radius), 1.0)).xy;
  } else {
    // The projection of the bounding cube's corners bounds the sphere's projection.
    for (int k = 0; k < 8; ++k) {
      vec3 q = centre + radius * vec3((k & 1) != 0 ? 1.0 : -1.0, (k & 2) != 0 ? 1.0 : -1.0,
                                      (k & 4) != 0 ? 1.0 : -1.0);
      vec4 c = projection * vec4(q, 1.0);
      lo = min(lo, c.xy / c.w);
      hi = max(hi, c.xy / c.w);
    }
  }
  vec2 ndc = mix(lo, hi, corner);
  vec4 front = projection * vec4(centre + vec3(0.0, 0.0, radius), 1.0);
  gl_Position = vec4(ndc, clamp(front.z / front.w, -1.0, 1.0), 1.0);
  // The pixel's ray, from the near plane to the far plane; both ends are affine in ndc.
  vec4 a = inverse_projection * vec4(ndc, -1.0, 1.0);
  vec4 b = inverse_projection * vec4(ndc, 1.0, 1.0);
  ray_origin = a.xyz / a.w;
  ray_direction = b.xyz / b.w - ray_origin;
}
)";

inline constexpr const char* sphere_fragment = R"(#version 450 core
layout(depth_greater) out float gl_FragDepth;
flat in vec3 centre;
flat in float radius;
flat in vec3 albedo;
in vec3 ray_origin;
in vec3 ray_direction;
uniform mat4 projection;
uniform int clip_count;
uniform vec4 clip_planes[6];  // view space; kept where dot(n, p) + w >= 0
layout(location = 0) out vec4 out_albedo;
layout(location = 1) out vec4 out_normal;
void main() {
  vec3 d = normalize(ray_direction);
  // Distances along the ray relative to the point nearest the centre, which keeps the
  // intersection accurate in single precision however far the ray starts.
  vec3 to_centre = centre - ray_origin;
  float t_mid = dot(to_centre, d);
  vec3 off = to_centre - t_mid * d;
  float h2 = radius * radius - dot(off, off);
  if (h2 < 0.0) discard;
  float half_chord = sqrt(h2);
  float t_in = t_mid - half_chord, t_out = t_mid + half_chord;
  vec3 normal = vec3(0.0);
  bool cap = false;
  for (int i = 0; i < clip_count; ++i) {
    vec3 n = clip_planes[i].xyz;
    float along = dot(n, d), dist = dot(n, ray_origin) + clip_planes[i].w;
    if (abs(along) < 1e-12) {
      if (dist < 0.0) discard;
      continue;
    }
    float t = -dist / along;
    if (along > 0.0) {
      if (t > t_in) { t_in = t; normal = -n; cap = true; }
    } else {
      t_out = min(t_out, t);
    }
  }
  if (t_in > t_out) discard;
  vec3 hit = ray_origin + t_in * d;
  if (!cap) normal = (hit - centre) / radius;
  vec4 clip = projection * vec4(hit, 1.0);
  gl_FragDepth = 0.5 * (clip.z / clip.w) + 0.5;
  out_albedo = vec4(cap ? 0.82 * albedo : albedo, 1.0);
  out_normal = vec4(0.5 * normalize(normal) + 0.5, 1.0);
}
)";

/// Meshes placed by instance (position, scale, rotation quaternion), opaque into the G-buffer or
/// translucent and lit directly (then `translucent_fragment`).
inline constexpr const char* mesh_vertex = R"(#version 450 core
layout(location = 0) in vec3 vertex_position;
layout(location = 1) in vec3 vertex_normal;
layout(location = 2) in vec4 position_scale;
layout(location = 3) in vec4 rotation;  // w x y z
layout(location = 4) in vec4 colour;
layout(location = 5) in vec2 patch_uv;
uniform mat4 view;
uniform mat4 projection;
uniform int clip_count;
uniform vec4 clip_planes[6];
uniform float lift;  // moves the surface this far towards the camera (a), see renderer.cpp
uniform bool perspective;
out float gl_ClipDistance[6];
out vec3 normal_view;
out vec3 position_view;
out vec2 grid;
flat out vec4 albedo;
vec3 rotate(vec4 q, vec3 v) {
  vec3 u = q.yzw;
  return v + 2.0 * cross(u, cross(u, v) + q.x * v);
}
void main() {
  vec3 world = position_scale.xyz + position_scale.w * rotate(rotation, vertex_position);
  vec4 p = view * vec4(world, 1.0);
  for (int i = 0; i < 6; ++i)
    gl_ClipDistance[i] = i < clip_count ? dot(clip_planes[i].xyz, p.xyz) + clip_planes[i].w : 1.0;
  p.xyz += lift * (perspective ? -normalize(p.xyz) : vec3(0.0, 0.0, 1.0));
  position_view = p.xyz;
  normal_view = mat3(view) * rotate(rotation, vertex_normal);
  albedo = colour;
  grid = patch_uv;
  gl_Position = projection * p;
}
)";

inline constexpr const char* mesh_fragment = R"(#version 450 core
in vec3 normal_view;
in vec3 position_view;
flat in vec4 albedo;
layout(location = 0) out vec4 out_albedo;
layout(location = 1) out vec4 out_normal;
void main() {
  vec3 n = normalize(normal_view) * (gl_FrontFacing ? 1.0 : -1.0);
  out_albedo = vec4(gl_FrontFacing ? albedo.rgb : 0.6 * albedo.rgb, 1.0);
  out_normal = vec4(0.5 * n + 0.5, 1.0);
}
)";

/// Shared lighting, spliced between a shader's head and body: Blinn-Phong with a key and a
/// fill light and a hemispheric ambient term.
inline constexpr const char* lighting = R"(
uniform vec3 key_direction;
uniform vec3 fill_direction;
uniform float key_intensity, fill_intensity, ambient_intensity, specular, shininess;
vec3 to_linear(vec3 c) { return pow(c, vec3(2.2)); }
vec3 to_srgb(vec3 c) { return pow(clamp(c, 0.0, 1.0), vec3(1.0 / 2.2)); }
// ao darkens the ambient term fully and the direct light by direct_ao (less), which keeps
// crevices readable without making the lit side flat.
vec3 shade(vec3 albedo_linear, vec3 n, vec3 v, float ao, float direct_ao) {
  vec3 h = normalize(key_direction + v);
  float nl = max(dot(n, key_direction), 0.0);
  float diffuse = key_intensity * nl + fill_intensity * max(dot(n, fill_direction), 0.0);
  float sky = 0.75 + 0.25 * n.y;
  float spec = nl > 0.0 ? specular * key_intensity * pow(max(dot(n, h), 0.0), shininess) : 0.0;
  return albedo_linear * (ambient_intensity * sky * ao + diffuse * direct_ao) + vec3(spec * direct_ao);
}
)";

inline constexpr const char* fullscreen_vertex = R"(#version 450 core
void main() {
  vec2 p = vec2((gl_VertexID << 1) & 2, gl_VertexID & 2);
  gl_Position = vec4(2.0 * p - 1.0, 0.0, 1.0);
}
)";

/// Screen-space ambient occlusion at the output resolution, from the supersampled depth and
/// normals: a normal-oriented hemisphere of samples, rotated per pixel by a 4x4 ordered pattern
/// that the blur pass averages out exactly.
inline constexpr const char* ao_fragment = R"(#version 450 core
uniform sampler2D depth_texture;
uniform sampler2D normal_texture;
uniform mat4 projection;
uniform mat4 inverse_projection;
uniform vec2 target_size;
uniform float radius;
uniform vec3 kernel[16];
out float ao;
vec3 view_position(vec2 uv, float depth) {
  vec4 p = inverse_projection * vec4(2.0 * uv - 1.0, 2.0 * depth - 1.0, 1.0);
  return p.xyz / p.w;
}
void main() {
  vec2 uv = gl_FragCoord.xy / target_size;
  float depth = texture(depth_texture, uv).r;
  if (depth >= 1.0) { ao = 1.0; return; }
  vec3 p = view_position(uv, depth);
  vec3 n = normalize(texture(normal_texture, uv).xyz * 2.0 - 1.0);
  ivec2 cell = ivec2(gl_FragCoord.xy) & 3;
  const float bayer[16] = float[16](0, 8, 2, 10, 12, 4, 14, 6, 3, 11, 1, 9, 15, 7, 13, 5);
  float angle = 6.2831853 * (bayer[cell.y * 4 + cell.x] + 0.5) / 16.0;
  vec3 helper = abs(n.z) < 0.9 ? vec3(0, 0, 1) : vec3(1, 0, 0);
  vec3 t = normalize(cross(helper, n));
  vec3 b = cross(n, t);
  vec3 tr = cos(angle) * t + sin(angle) * b;
  vec3 br = cross(n, tr);
  float occluded = 0.0;
  for (int i = 0; i < 16; ++i) {
    vec3 s = p + radius * (kernel[i].x * tr + kernel[i].y * br + kernel[i].z * n);
    vec4 c = projection * vec4(s, 1.0);
    vec2 suv = 0.5 * c.xy / c.w + 0.5;
    if (any(lessThan(suv, vec2(0.0))) || any(greaterThan(suv, vec2(1.0)))) continue;
    float sd = texture(depth_texture, suv).r;
    if (sd >= 1.0) continue;
    float scene_z = view_position(suv, sd).z;
    float range = smoothstep(0.0, 1.0, radius / abs(p.z - scene_z));
    occluded += (scene_z >= s.z + 0.02 * radius ? 1.0 : 0.0) * range;
  }
  ao = 1.0 - occluded / 16.0;
}
)";

/// 4x4 blur of the ambient occlusion that ignores samples at a different depth, so occlusion
/// does not bleed across silhouettes.
inline constexpr const char* ao_blur_fragment = R"(#version 450 core
uniform sampler2D ao_texture;
uniform sampler2D depth_texture;
uniform mat4 inverse_projection;
uniform vec2 target_size;
uniform float radius;
out float ao;
float view_z(vec2 uv) {
  float d = texture(depth_texture, uv).r;
  vec4 p = inverse_projection * vec4(2.0 * uv - 1.0, 2.0 * d - 1.0, 1.0);
  return p.z / p.w;
}
void main() {
  vec2 uv = gl_FragCoord.xy / target_size;
  float z = view_z(uv);
  float sum = 0.0, weight = 0.0;
  for (int j = -2; j < 2; ++j)
    for (int i = -2; i < 2; ++i) {
      vec2 suv = (gl_FragCoord.xy + vec2(i, j) + 0.5) / target_size;
      float w = abs(view_z(suv) - z) < 0.5 * radius ? 1.0 : 0.0;
      sum += w * texture(ao_texture, suv).r;
      weight += w;
    }
  ao = weight > 0.0 ? sum / weight : 1.0;
}
)";

/// Deferred shading of the G-buffer at the supersampled resolution.
inline constexpr const char* composite_fragment_head = R"(#version 450 core
uniform sampler2D albedo_texture;
uniform sampler2D normal_texture;
uniform sampler2D depth_texture;
uniform sampler2D ao_texture;
uniform mat4 inverse_projection;
uniform vec2 target_size;
uniform bool perspective;
uniform vec3 background;
uniform float ao_strength;
uniform float outline;
uniform float outline_step;
uniform float edge_depth;
out vec4 colour;
)";

inline constexpr const char* composite_fragment_body = R"(
vec3 view_position(ivec2 px) {
  float d = texelFetch(depth_texture, px, 0).r;
  vec4 p = inverse_projection * vec4(2.0 * (vec2(px) + 0.5) / target_size - 1.0, 2.0 * d - 1.0, 1.0);
  return p.xyz / p.w;
}
void main() {
  ivec2 px = ivec2(gl_FragCoord.xy);
  float depth = texelFetch(depth_texture, px, 0).r;
  // Depth edges: a neighbour one output pixel away much farther (or background) marks the
  // silhouette of the nearer surface.
  float edge = 0.0;
  if (outline > 0.0 && depth < 1.0) {
    float z = view_position(px).z;
    ivec2 size = ivec2(target_size);
    ivec2 steps[4] = ivec2[4](ivec2(1, 0), ivec2(-1, 0), ivec2(0, 1), ivec2(0, -1));
    for (int i = 0; i < 4; ++i) {
      ivec2 q = clamp(px + int(outline_step) * steps[i], ivec2(0), size - 1);
      float dq = texelFetch(depth_texture, q, 0).r;
      float gap = dq >= 1.0 ? 1e9 : z - view_position(q).z;
      edge = max(edge, smoothstep(edge_depth, 2.0 * edge_depth, gap));
    }
  }
  if (depth >= 1.0) { colour = vec4(background, 1.0); return; }
  vec3 albedo = to_linear(texelFetch(albedo_texture, px, 0).rgb);
  vec3 n = normalize(texelFetch(normal_texture, px, 0).xyz * 2.0 - 1.0);
  vec3 v = perspective ? -normalize(view_position(px)) : vec3(0.0, 0.0, 1.0);
  float ao = mix(1.0, texture(ao_texture, (vec2(px) + 0.5) / target_size).r, ao_strength);
  vec3 lit = shade(albedo, n, v, ao, mix(1.0, ao, 0.5));
  lit *= 1.0 - outline * edge;
  colour = vec4(to_srgb(lit), 1.0);
}
)";

/// Translucent meshes (the ideal superball over its clump): lit like the rest, more opaque at
/// grazing angles (a Fresnel-like rim) so that the outline of the shape reads.
inline constexpr const char* translucent_fragment_head = R"(#version 450 core
in vec3 normal_view;
in vec3 position_view;
in vec2 grid;
flat in vec4 albedo;
uniform bool perspective;
uniform float grid_lines;  // per patch side; 0: none
uniform float grid_width;  // half-width of a line, in (supersampled) pixels
uniform vec3 grid_colour;
out vec4 colour;
)";

inline constexpr const char* translucent_fragment_body = R"(
void main() {
  vec3 n = normalize(normal_view);
  vec3 v = perspective ? -normalize(position_view) : vec3(0.0, 0.0, 1.0);
  if (dot(n, v) < 0.0) n = -n;
  float facing = clamp(dot(n, v), 0.0, 1.0);
  float alpha = albedo.a + (1.0 - albedo.a) * 0.7 * pow(1.0 - facing, 3.0);
  vec3 lit = shade(to_linear(albedo.rgb), n, v, 1.0, 1.0);
  if (grid_lines > 0.0) {
    // Thin lines of the cube-patch grid, a cage that shows the ideal shape; width in pixels
    // from the screen-space derivative, so they stay crisp and anti-aliased at any size.
    vec2 g = grid * grid_lines;
    vec2 dist = abs(fract(g + 0.5) - 0.5) / max(fwidth(g), vec2(1e-6));
    float line = 1.0 - clamp(min(dist.x, dist.y) - grid_width, 0.0, 1.0);
    lit = mix(lit, to_linear(grid_colour), line);
    alpha = mix(alpha, 0.75, line);
  }
  colour = vec4(to_srgb(lit), alpha);
}
)";

/// Box filter of k x k supersampled pixels, averaged in linear light.
inline constexpr const char* downsample_fragment = R"(#version 450 core
uniform sampler2D image;
uniform int factor;
out vec4 colour;
void main() {
  ivec2 base = ivec2(gl_FragCoord.xy) * factor;
  vec3 sum = vec3(0.0);
  for (int j = 0; j < factor; ++j)
    for (int i = 0; i < factor; ++i) sum += pow(texelFetch(image, base + ivec2(i, j), 0).rgb, vec3(2.2));
  colour = vec4(pow(sum / float(factor * factor), vec3(1.0 / 2.2)), 1.0);
}
)";

}  // namespace superdem::render::shaders
