// What right_build.cpp makes with findpath's own build settings.
#pragma once

namespace findpath {
class Model;
}

const findpath::Model* makeOneObjectModel();
void destroyModel(const findpath::Model* model);
