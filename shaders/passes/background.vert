// Background pass: one triangle covering the viewport at the far plane (depth 1), so that
// with depth test LESS_OR_EQUAL it only lands where no geometry was drawn.
#version 460
void main() {
    vec2 uv = vec2((gl_VertexIndex << 1) & 2, gl_VertexIndex & 2);
    gl_Position = vec4(uv * 2.0 - 1.0, 1.0, 1.0);
}
