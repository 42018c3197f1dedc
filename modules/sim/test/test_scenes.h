#pragma once
// Scenes built in code for the sim module's tests (the example scene files are read
// by the runtime's tests): a board with stains, an eraser and a choice; a body with
// limbs, a towel timer, a flag and a person.
#include "rtlplan/sim/scene.h"

namespace rtlplan::sim::test {

inline Scene BoardScene() {
  Scene s;
  s.name = "board";
  Body board;
  board.name = "board";
  board.shape.kind = Shape::Kind::kBox;
  board.shape.center = Vec3(0.45, 0, 0.015);
  board.shape.half = Vec3(0.2, 0.5, 0.005);
  board.contact = true;
  board.wipeable = Wipeable{};
  board.obstacle = -0.01;
  s.bodies.push_back(board);
  Holdable eraser;
  eraser.name = "eraser";
  eraser.lands_on = "board";
  eraser.picked_by = "eraser";
  s.holdables.push_back(eraser);
  s.choices.push_back({.name = "side", .options = {"left", "right"}, .initial = "left"});
  Target stain;
  stain.name = "stain";
  stain.kind = Target::Kind::kStain;
  stain.of = "board";
  Target at_eraser;
  at_eraser.name = "eraser";
  at_eraser.kind = Target::Kind::kHoldable;
  at_eraser.of = "eraser";
  s.targets = {stain, at_eraser};
  Observation holding{.name = "eraser", .kind = Observation::Kind::kHolding, .of = "eraser"};
  Observation left{.name = "left", .kind = Observation::Kind::kChoice, .of = "side", .option = "left"};
  Observation dirty{.name = "stain", .kind = Observation::Kind::kDirty, .of = "board"};
  Observation near{.name = "at_stain", .kind = Observation::Kind::kNear, .of = "stain"};
  near.within = 0.05;
  s.observations = {holding, left, dirty, near};
  return s;
}

inline Scene BodyScene() {
  Scene s;
  s.name = "body";
  Body legs;
  legs.name = "legs";
  legs.shape.kind = Shape::Kind::kCylinder;
  legs.shape.center = Vec3(0.42, -0.3, 0.15);
  legs.shape.axis = Vec3::UnitY();
  legs.shape.radius = 0.07;
  legs.shape.half_length = 0.25;
  legs.contact = true;
  legs.obstacle = -0.01;
  Body back;
  back.name = "back";
  back.shape.kind = Shape::Kind::kPatch;
  back.shape.center = Vec3(0.45, 0.12, 0.25);
  back.shape.half = Vec3(0.15, 0.09, 0);
  back.shape.curvature_y = -1.5;
  back.contact = true;
  s.bodies = {legs, back};
  s.timers.push_back({.name = "towel", .duration = 30.0, .running = true, .started_by = "dip"});
  s.flags.push_back({.name = "back"});
  Person person;
  person.name = "person";
  person.served_by = "bowl";
  Body hand;
  hand.name = "hand";
  hand.shape.kind = Shape::Kind::kSphere;
  hand.shape.center = Vec3(0.8, -0.1, 0.3);
  hand.shape.radius = 0.05;
  hand.obstacle = 0.1;
  person.bodies.push_back(hand);
  s.people.push_back(person);
  Target dip{.name = "dip", .kind = Target::Kind::kPoint, .point = Vec3(0.66, -0.08, 0.1)};
  Target bowl{.name = "bowl", .kind = Target::Kind::kPoint, .point = Vec3(0.66, -0.08, 0.25)};
  Target at_hand{.name = "hand", .kind = Target::Kind::kPersonBody, .of = "person", .body = "hand",
                 .offset = Vec3(0, 0, 0.05)};
  s.targets = {dip, bowl, at_hand};
  Observation wet{.name = "wet", .kind = Observation::Kind::kTimer, .of = "towel"};
  Observation gesture{.name = "back", .kind = Observation::Kind::kFlag, .of = "back"};
  gesture.latency = 0.5;
  Observation human{.name = "human", .kind = Observation::Kind::kPresent, .of = "person"};
  Observation inside{.name = "hand_in", .kind = Observation::Kind::kInside, .of = "person", .body = "hand"};
  inside.min = Vec3(0.2, -0.5, 0.0);
  inside.max = Vec3(0.7, 0.5, 0.5);
  s.observations = {wet, gesture, human, inside};
  return s;
}

}  // namespace rtlplan::sim::test
