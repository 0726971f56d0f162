"""Homework: answers checked, mistakes named, classes graded, variants and keys made."""
