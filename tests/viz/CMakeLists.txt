# tests of viz
