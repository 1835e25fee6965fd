//! radiant-sampling: pure sampling math.
