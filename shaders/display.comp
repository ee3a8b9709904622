// display.comp — placeholder for the viewer's tone-mapping kernel.
#version 460
layout(local_size_x = 8, local_size_y = 8) in;
void main() {}
