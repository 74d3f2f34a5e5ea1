//! The routing table: who wants which (name, source). Owned by the router
//! task alone; a cache makes the per-frame lookup two hash probes.

use std::sync::Arc;

use oberon_protocol::glob::glob_match;

use crate::fasthash::FastMap;

/// Index of a link in the router's slab.
pub type LinkId = u32;

/// One subscription filter of a link.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Filter {
    pub id: u32,
    pub name: String,
    pub source: String,
}

/// Bounds the cache against a sender inventing names without end.
const CACHE_LIMIT: usize = 16 * 1024;

#[derive(Debug, Default)]
pub struct RoutingTable {
    filters: FastMap<LinkId, Vec<Filter>>,
    /// name -> source -> receivers, each once.
    cache: FastMap<String, FastMap<String, Arc<[LinkId]>>>,
    cached: usize,
    /// Counts changes of the filters: what was looked up under an older
    /// version may be stale.
    version: u64,
}

impl RoutingTable {
    pub fn new() -> RoutingTable {
        RoutingTable::default()
    }

    /// Adds or replaces (same id) a filter of `link`.
    pub fn subscribe(&mut self, link: LinkId, filter: Filter) {
        let filters = self.filters.entry(link).or_default();
        filters.retain(|f| f.id != filter.id);
        filters.push(filter);
        self.invalidate();
    }

    pub fn unsubscribe(&mut self, link: LinkId, id: u32) {
        if let Some(filters) = self.filters.get_mut(&link) {
            filters.retain(|f| f.id != id);
        }
        self.invalidate();
    }

    pub fn remove_link(&mut self, link: LinkId) {
        self.filters.remove(&link);
        self.invalidate();
    }

    pub fn filters(&self, link: LinkId) -> &[Filter] {
        self.filters.get(&link).map(Vec::as_slice).unwrap_or(&[])
    }

    pub fn version(&self) -> u64 {
        self.version
    }

    fn invalidate(&mut self) {
        self.cache.clear();
        self.cached = 0;
        self.version += 1;
    }

    /// Every link with a filter matching (name, source), each once, in
    /// ascending link order. The sender is not excluded here.
    pub fn receivers(&mut self, name: &str, source: &str) -> Arc<[LinkId]> {
        if let Some(hit) = self.cache.get(name).and_then(|m| m.get(source)) {
            return hit.clone();
        }
        let mut links: Vec<LinkId> = self
            .filters
            .iter()
            .filter(|(_, fs)| {
                fs.iter()
                    .any(|f| glob_match(&f.name, name) && glob_match(&f.source, source))
            })
            .map(|(link, _)| *link)
            .collect();
        links.sort_unstable();
        let links: Arc<[LinkId]> = links.into();
        if self.cached >= CACHE_LIMIT {
            self.invalidate();
        }
        self.cached += 1;
        self.cache
            .entry(name.to_owned())
            .or_default()
            .insert(source.to_owned(), links.clone());
        links
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn filter(id: u32, name: &str, source: &str) -> Filter {
        Filter {
            id,
            name: name.into(),
            source: source.into(),
        }
    }

    #[test]
    fn one_copy_per_link_even_with_overlapping_filters() {
        let mut t = RoutingTable::new();
        t.subscribe(1, filter(1, "HEADING", "*"));
        t.subscribe(1, filter(2, "HEAD*", "sampler"));
        t.subscribe(2, filter(1, "DEPTH", "*"));
        assert_eq!(&*t.receivers("HEADING", "sampler"), &[1]);
        assert_eq!(&*t.receivers("DEPTH", "sampler"), &[2]);
        assert!(t.receivers("YAW_RATE", "sampler").is_empty());
    }

    #[test]
    fn source_filter_and_cache_invalidation() {
        let mut t = RoutingTable::new();
        t.subscribe(3, filter(1, "*", "sonar"));
        assert!(t.receivers("HEADING", "sampler").is_empty());
        assert_eq!(&*t.receivers("PING", "sonar"), &[3]);
        t.subscribe(4, filter(9, "HEADING", "s*"));
        assert_eq!(&*t.receivers("HEADING", "sampler"), &[4]);
        t.unsubscribe(4, 9);
        assert!(t.receivers("HEADING", "sampler").is_empty());
        t.remove_link(3);
        assert!(t.receivers("PING", "sonar").is_empty());
    }
}
