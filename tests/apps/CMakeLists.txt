# tests of apps
