//! Recording a frame's draws into a render pass, and counting their triangles.

use super::WgpuRenderer;
use super::batch::{Batch, Draw, DrawKind};
use super::pipelines::Pipelines;

impl WgpuRenderer {
    /// Records `draws` into `pass` with the pipelines `p` (`d3`: 1 for a 3D figure).
    pub(super) fn record(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        p: &Pipelines,
        d3: usize,
        draws: &[Draw],
    ) {
        let raster_groups: Vec<&wgpu::BindGroup> = self.raster_cache.iter().map(|c| &c.1).collect();
        pass.set_bind_group(0, &self.bind_group, &[]);
        for draw in draws {
            let range = draw.instances.clone();
            let (pipeline, buffer) = match draw.kind {
                DrawKind::Lines => (&p.lines[d3], self.lines.buffer.as_ref()),
                DrawKind::Markers => (&p.markers[d3], self.markers.buffer.as_ref()),
                DrawKind::Shapes => (&p.shapes, self.shapes.buffer.as_ref()),
                DrawKind::Spheres(_) | DrawKind::Cuboids | DrawKind::Solid { .. } => {
                    (&p.mesh, self.meshes.buffer.as_ref())
                }
                DrawKind::Capsules { opaque, .. } => {
                    let k = if d3 == 0 {
                        0
                    } else if opaque {
                        1
                    } else {
                        2
                    };
                    (&p.capsules[k], self.capsules.buffer.as_ref())
                }
                DrawKind::Image(_) => (&p.image, self.images.buffer.as_ref()),
                DrawKind::Tree(k) => (&p.lines[d3], self.trees.get(k).map(|t| &t.buffer)),
            };
            let Some(buffer) = buffer else {
                continue;
            };
            pass.set_pipeline(pipeline);
            match draw.kind {
                DrawKind::Solid { first, count } => {
                    let Some(vertices) = &self.solid_vertices.buffer else {
                        continue;
                    };
                    pass.set_vertex_buffer(0, vertices.slice(..));
                    pass.set_vertex_buffer(1, buffer.slice(..));
                    pass.draw(first..first + count, range);
                }
                DrawKind::Spheres(_) | DrawKind::Cuboids | DrawKind::Capsules { .. } => {
                    pass.set_vertex_buffer(0, self.mesh_vertices.slice(..));
                    pass.set_vertex_buffer(1, buffer.slice(..));
                    pass.set_index_buffer(self.mesh_indices.slice(..), wgpu::IndexFormat::Uint32);
                    let indices = match draw.kind {
                        DrawKind::Spheres(lod) => self.sphere_indices[lod].clone(),
                        DrawKind::Capsules { lod, .. } => self.capsule_indices[lod].clone(),
                        _ => self.cube_indices.clone(),
                    };
                    pass.draw_indexed(indices, 0, range);
                }
                DrawKind::Image(k) => {
                    pass.set_bind_group(1, raster_groups[k], &[]);
                    pass.set_vertex_buffer(0, buffer.slice(..));
                    pass.draw(0..6, range);
                }
                _ => {
                    pass.set_vertex_buffer(0, buffer.slice(..));
                    pass.draw(0..6, range);
                }
            }
        }
    }

    /// Triangles the draws of `batch` submit.
    pub(super) fn triangles(&self, batch: &Batch) -> u64 {
        let len = |r: &std::ops::Range<u32>| u64::from(r.end - r.start);
        batch
            .draws
            .iter()
            .map(|d| {
                let per = match d.kind {
                    DrawKind::Spheres(lod) => len(&self.sphere_indices[lod]) / 3,
                    DrawKind::Capsules { lod, .. } => len(&self.capsule_indices[lod]) / 3,
                    DrawKind::Cuboids => len(&self.cube_indices) / 3,
                    DrawKind::Solid { count, .. } => u64::from(count) / 3,
                    _ => 2,
                };
                per * len(&d.instances)
            })
            .sum()
    }
}
