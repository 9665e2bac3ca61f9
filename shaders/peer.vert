#version 460
// The peer rasterizer's vertex stage: positions arrive in clip space from the
// host transform. Vulkan's framebuffer is y down like vkscan's images, while
// vkscan's NDC is y up, hence the flip.
layout(location = 0) in vec4 clip;
void main() { gl_Position = vec4(clip.x, -clip.y, clip.z, clip.w); }
