//! `manifest.json`: every artifact of an output directory with its kind, scene, planner,
//! renderer, size and SHA-256, for CI artifact upload and integrity checks.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::planner::PlannerId;
use crate::render::{RendererInfo, RendererKind};

/// What an artifact is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ArtifactKind {
    /// `results.json`, `runs.jsonl`.
    Results,
    /// `runs.csv`, `summary.csv`, `comparisons.csv`.
    Csv,
    /// `summary.json`, `comparisons.json`.
    Summary,
    /// A chart under `charts/`.
    Chart,
    /// A figure under `figures/`.
    Figure,
    /// `report.html`.
    Report,
    /// A LaTeX or Markdown table under `tables/`.
    Table,
    /// An animation under `animations/`.
    Animation,
}

impl ArtifactKind {
    /// Every kind.
    pub const ALL: [ArtifactKind; 8] = [
        ArtifactKind::Results,
        ArtifactKind::Csv,
        ArtifactKind::Summary,
        ArtifactKind::Chart,
        ArtifactKind::Figure,
        ArtifactKind::Report,
        ArtifactKind::Table,
        ArtifactKind::Animation,
    ];
}

/// One written file.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct ArtifactInfo {
    /// Path relative to the output directory, `/`-separated.
    pub path: String,
    /// What it is.
    pub kind: ArtifactKind,
    /// Scene it belongs to, if any.
    pub scene: Option<String>,
    /// Planner it shows, if exactly one.
    pub planner: Option<PlannerId>,
    /// Renderer that drew it (`plotters`, `wgpu`), for images.
    pub renderer: Option<RendererKind>,
    /// GPU adapter, when a GPU renderer drew it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub adapter: Option<String>,
    /// Size in bytes.
    pub bytes: u64,
    /// SHA-256 of the contents, lowercase hex.
    pub sha256: String,
}

impl ArtifactInfo {
    /// An artifact with the given contents (size and hash computed from them).
    pub fn new(path: &str, kind: ArtifactKind, contents: &[u8]) -> ArtifactInfo {
        ArtifactInfo {
            path: path.to_string(),
            kind,
            scene: None,
            planner: None,
            renderer: None,
            adapter: None,
            bytes: contents.len() as u64,
            sha256: sha256_hex(contents),
        }
    }

    /// With its scene.
    pub fn with_scene(mut self, scene: &str) -> ArtifactInfo {
        self.scene = Some(scene.to_string());
        self
    }

    /// With its planner.
    pub fn with_planner(mut self, planner: PlannerId) -> ArtifactInfo {
        self.planner = Some(planner);
        self
    }

    /// With the renderer (and adapter) that drew it.
    pub fn with_renderer(mut self, r: RendererInfo) -> ArtifactInfo {
        self.renderer = Some(r.renderer);
        self.adapter = r.adapter;
        self
    }

    /// The renderer that drew it, when recorded.
    pub fn renderer_info(&self) -> Option<RendererInfo> {
        Some(RendererInfo {
            renderer: self.renderer?,
            adapter: self.adapter.clone(),
        })
    }
}

/// Largest `manifest.json` read back (64 MiB); a larger one is treated as missing.
pub const MAX_MANIFEST_BYTES: u64 = 64 << 20;

/// The contents of `manifest.json`.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Manifest {
    /// planfig version that wrote the manifest.
    pub planfig_version: String,
    /// Renderer of the figures, when known.
    pub render: Option<RendererInfo>,
    /// Every artifact (the manifest itself excluded).
    pub artifacts: Vec<ArtifactInfo>,
}

impl Manifest {
    /// The manifest of these artifacts, written by this planfig; the figures' renderer is
    /// that of the first figure.
    pub fn new(artifacts: Vec<ArtifactInfo>) -> Manifest {
        let render = artifacts
            .iter()
            .filter(|a| a.kind == ArtifactKind::Figure)
            .find_map(ArtifactInfo::renderer_info);
        Manifest {
            planfig_version: env!("CARGO_PKG_VERSION").to_string(),
            render,
            artifacts,
        }
    }

    /// The artifact at a relative path.
    pub fn get(&self, path: &str) -> Option<&ArtifactInfo> {
        self.artifacts.iter().find(|a| a.path == path)
    }

    /// Reads a manifest; `None` when it is missing or unreadable (it is only used to know
    /// what an earlier generation wrote, never trusted for hashes).
    pub fn read(path: &Path) -> Option<Manifest> {
        let bytes = crate::fsutil::read_regular(path, MAX_MANIFEST_BYTES).ok()?;
        serde_json::from_slice(&bytes).ok()
    }
}

/// SHA-256 of `bytes` as lowercase hex.
pub fn sha256_hex(bytes: &[u8]) -> String {
    crate::fsutil::sha256_hex(bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sha256_of_known_input() {
        assert_eq!(
            sha256_hex(b"abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
    }

    #[test]
    fn kinds_serialise_lowercase() {
        let a = ArtifactInfo::new("charts/x.png", ArtifactKind::Chart, b"")
            .with_renderer(RendererInfo::plotters());
        let j = serde_json::to_string(&a).unwrap();
        assert!(j.contains(r#""kind":"chart""#), "{j}");
        assert!(!j.contains("adapter"), "{j}");
    }
}
